# A training scene (semex dataset --scene): a small repair dock of 90 x 30 m with steel
# sheet-pile walls painted green under a timber fender line, holding two boats side by side:
# a 38 m trawler (high bow, wheelhouse forward, a gantry aft) and a 30 m tug (a tall
# house midships, a black hull with a wide fender); scaffold towers, a scissor lift, drums
# and a generator on the floor; overcast, flat light. Two hulls and the gap between them
# teach that floor seen between vessels is floor. Randomised per image as the default scene.
# Not the test scene nor the validation dock.
scene:
  name: dock_two_boats
  workspace: {min: [0.0, 0.0, 0.0], max: [90.0, 30.0, 8.0]}
  default_viewpoint: {position: [8.0, 3.0, 3.0], yaw_deg: 25.0}
  lighting:
    sun_azimuth_deg: 150.0
    sun_elevation_deg: 45.0
    sun_colour: [230, 232, 235]
    sun_intensity: 0.45
    ambient: [185, 188, 192]
    sky_zenith_colour: [165, 168, 172]
    sky_horizon_colour: [205, 207, 210]
    haze_density: 0.012
    haze_colour: [205, 207, 210]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:  {base_colour: [95, 92, 88], secondary_colour: [60, 58, 55], texture: concrete, texture_scale: 1.0, roughness: 0.95}
    pile_green:  {base_colour: [60, 95, 70], secondary_colour: [120, 75, 40], texture: rust, texture_scale: 0.6, roughness: 0.7}
    fender_wood: {base_colour: [90, 70, 50], secondary_colour: [60, 45, 30], texture: brick, texture_scale: 0.5, roughness: 1.0}
    head_block:  {base_colour: [175, 170, 160], secondary_colour: [120, 115, 108], texture: brick, texture_scale: 1.0, roughness: 0.9}
    trawler_hull: {base_colour: [200, 120, 30], secondary_colour: [110, 60, 30], texture: rust, texture_scale: 1.0, roughness: 0.5,
                   band_below_z: 2.2, band_colour: [40, 40, 40]}
    trawler_house: {base_colour: [230, 230, 225], texture: paint, texture_scale: 1.0, roughness: 0.5}
    gantry_steel: {base_colour: [90, 90, 95], secondary_colour: [140, 80, 40], texture: rust, texture_scale: 0.5, roughness: 0.6}
    tug_hull:    {base_colour: [25, 25, 28], secondary_colour: [100, 60, 40], texture: paint, texture_scale: 1.0, roughness: 0.5,
                  band_below_z: 2.0, band_colour: [150, 40, 35]}
    tug_house:   {base_colour: [235, 200, 60], texture: paint, texture_scale: 1.0, roughness: 0.5}
    tug_fender:  {base_colour: [20, 20, 20], texture: concrete, texture_scale: 0.3, roughness: 1.0}
    keel_block:  {base_colour: [130, 105, 80], secondary_colour: [80, 60, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    scaffold:    {base_colour: [175, 178, 182], texture: metal, texture_scale: 0.5, roughness: 0.4}
    lift_red:    {base_colour: [200, 40, 40], texture: paint, texture_scale: 0.8, roughness: 0.5}
    drum_blue:   {base_colour: [40, 70, 170], texture: metal, texture_scale: 0.5, roughness: 0.5}
    generator_green: {base_colour: [70, 120, 60], texture: metal, texture_scale: 1.0, roughness: 0.6}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [95.0, 35.0, 0.0]}
    - {name: south_pile, type: box, class: harbor_wall, material: pile_green, min: [-5.0, -4.0, -1.0], max: [95.0, 0.0, 6.5]}
    - {name: south_fender, type: box, class: harbor_wall, material: fender_wood, min: [-5.0, -4.0, 6.5], max: [95.0, 0.3, 7.4]}
    - {name: north_pile, type: box, class: harbor_wall, material: pile_green, min: [-5.0, 30.0, -1.0], max: [95.0, 34.0, 6.5]}
    - {name: north_fender, type: box, class: harbor_wall, material: fender_wood, min: [-5.0, 29.7, 6.5], max: [95.0, 34.0, 7.4]}
    - {name: head_wall,  type: box, class: harbor_wall, material: head_block, min: [-4.0, 0.0, -1.0], max: [0.0, 30.0, 7.4]}
    - {name: far_wall,   type: box, class: harbor_wall, material: head_block, min: [90.0, 0.0, -1.0], max: [93.0, 30.0, 7.4]}

    # The trawler: 38 m from x = 15 along y = 9, bow high, wheelhouse forward, gantry aft.
    - {name: trawler_hull, type: hull, class: vessel, material: trawler_hull, stern_keel: [15.0, 9.0, 1.0], yaw_deg: 0.0,
       length: 38.0, beam: 9.0, depth: 4.5, bow_fraction: 0.35, bilge_exponent: 3.0, sheer: 1.5}
    - {name: trawler_house, type: box, class: vessel, material: trawler_house, min: [38.0, 6.0, 6.0], max: [45.0, 12.0, 9.5]}
    - {name: trawler_mast, type: cylinder, class: vessel, material: gantry_steel, base: [42.0, 9.0, 9.5], radius: 0.2, height: 4.0, segments: 8}
    - {name: gantry_leg, type: box, class: vessel, material: gantry_steel, min: [16.0, 5.0, 5.5], max: [16.6, 5.6, 11.0],
       repeat: {count: 2, offset: [0.0, 7.4, 0.0]}}
    - {name: gantry_beam, type: box, class: vessel, material: gantry_steel, min: [16.0, 5.0, 11.0], max: [16.6, 13.0, 11.6]}
    - {name: trawler_blocks, type: box, class: unknown, material: keel_block, min: [17.0, 8.0, 0.0], max: [18.2, 10.0, 1.0],
       repeat: {count: 5, offset: [6.5, 0.0, 0.0]}}

    # The tug: 30 m from x = 40 along y = 22.
    - {name: tug_hull, type: hull, class: vessel, material: tug_hull, stern_keel: [40.0, 22.0, 1.0], yaw_deg: -2.0,
       length: 30.0, beam: 10.0, depth: 4.0, bow_fraction: 0.4, bilge_exponent: 2.5, sheer: 0.8}
    - {name: tug_fender, type: box, class: vessel, material: tug_fender, min: [43.0, 16.6, 3.8], max: [66.0, 27.2, 4.6]}
    - {name: tug_house, type: box, class: vessel, material: tug_house, min: [50.0, 19.0, 5.0], max: [60.0, 25.0, 8.0]}
    - {name: tug_wheelhouse, type: box, class: vessel, material: tug_house, min: [53.0, 19.5, 8.0], max: [58.0, 24.5, 10.5]}
    - {name: tug_blocks, type: box, class: unknown, material: keel_block, min: [42.0, 21.0, 0.0], max: [43.2, 23.0, 1.0],
       repeat: {count: 4, offset: [6.5, 0.0, 0.0]}}

    # Scaffold towers beside the trawler, a scissor lift by the tug, drums and a generator.
    - {name: scaffold_tower, type: box, class: unknown, material: scaffold, movable: true, min: [20.0, 2.0, 0.0], max: [22.0, 3.2, 6.0],
       repeat: {count: 3, offset: [9.0, 0.0, 0.0]}}
    - {name: scissor_base, type: box, class: unknown, material: lift_red, movable: true, min: [70.0, 25.0, 0.0], max: [72.5, 26.2, 1.2]}
    - {name: scissor_deck, type: box, class: unknown, material: lift_red, movable: true, min: [70.0, 25.0, 4.0], max: [72.5, 26.2, 4.3]}
    - {name: drums, type: cylinder, class: unknown, material: drum_blue, movable: true, base: [78.0, 5.0, 0.0], radius: 0.3, height: 0.9, segments: 12,
       repeat: {count: 5, offset: [0.0, 0.8, 0.0]}}
    - {name: generator, type: box, class: unknown, material: generator_green, movable: true, min: [80.0, 14.0, 0.0], max: [83.0, 15.4, 1.8]}
