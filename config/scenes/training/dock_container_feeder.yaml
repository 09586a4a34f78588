# A training scene (semex dataset --scene): a 140 x 30 m dock with concrete walls faced by
# vertical rubber fender panels, holding a 110 m container feeder: a red hull over a black
# boot-topping, hatch covers and cell guides forward, a tall white superstructure aft and a
# funnel; rail-mounted cranes on both quays, a generator set, cable drums and a welding
# cabin on the floor; clear midday light. Randomised per image as the default scene. Not the
# test scene nor the validation dock.
scene:
  name: dock_container_feeder
  workspace: {min: [0.0, 0.0, 0.0], max: [140.0, 30.0, 8.0]}
  default_viewpoint: {position: [12.0, 3.0, 3.0], yaw_deg: 20.0}
  lighting:
    sun_azimuth_deg: 170.0
    sun_elevation_deg: 70.0
    sun_colour: [255, 250, 240]
    sun_intensity: 1.0
    ambient: [150, 155, 165]
    sky_zenith_colour: [60, 110, 200]
    sky_horizon_colour: [170, 195, 230]
    haze_density: 0.003
    haze_colour: [170, 195, 230]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:  {base_colour: [165, 160, 150], secondary_colour: [110, 105, 98], texture: concrete, texture_scale: 2.5, roughness: 0.95}
    wall_concrete: {base_colour: [150, 150, 146], secondary_colour: [105, 105, 100], texture: concrete, texture_scale: 4.0, roughness: 0.9}
    fender_rubber: {base_colour: [30, 30, 32], texture: concrete, texture_scale: 0.5, roughness: 1.0}
    gate_steel:  {base_colour: [95, 100, 105], secondary_colour: [140, 80, 40], texture: rust, texture_scale: 1.5, roughness: 0.6}
    hull_red:    {base_colour: [170, 40, 35], secondary_colour: [100, 60, 40], texture: rust, texture_scale: 3.0, roughness: 0.5,
                  band_below_z: 4.0, band_colour: [30, 30, 32]}
    hatch_grey:  {base_colour: [90, 95, 100], secondary_colour: [130, 80, 45], texture: metal, texture_scale: 2.0, roughness: 0.6}
    house_white: {base_colour: [238, 238, 232], texture: paint, texture_scale: 1.2, roughness: 0.4}
    funnel_blue: {base_colour: [30, 60, 130], secondary_colour: [230, 230, 230], texture: paint, texture_scale: 1.0, roughness: 0.5}
    keel_block:  {base_colour: [115, 95, 75], secondary_colour: [70, 55, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    crane_green: {base_colour: [50, 130, 80], secondary_colour: [90, 70, 50], texture: rust, texture_scale: 1.0, roughness: 0.5}
    genset_orange: {base_colour: [220, 110, 30], texture: metal, texture_scale: 1.0, roughness: 0.6}
    drum_wood:   {base_colour: [150, 110, 70], texture: brick, texture_scale: 0.3, roughness: 1.0}
    cabin_grey:  {base_colour: [120, 125, 130], texture: metal, texture_scale: 1.0, roughness: 0.6}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [145.0, 35.0, 0.0]}
    - {name: south_wall, type: box, class: harbor_wall, material: wall_concrete, min: [-5.0, -4.0, -1.0], max: [145.0, 0.0, 10.0]}
    - {name: north_wall, type: box, class: harbor_wall, material: wall_concrete, min: [-5.0, 30.0, -1.0], max: [145.0, 34.0, 10.0]}
    - {name: fender_s, type: box, class: harbor_wall, material: fender_rubber, min: [4.0, 0.0, 2.0], max: [5.2, 0.5, 9.5],
       repeat: {count: 12, offset: [11.0, 0.0, 0.0]}}
    - {name: fender_n, type: box, class: harbor_wall, material: fender_rubber, min: [4.0, 29.5, 2.0], max: [5.2, 30.0, 9.5],
       repeat: {count: 12, offset: [11.0, 0.0, 0.0]}}
    - {name: head_wall,  type: box, class: harbor_wall, material: wall_concrete, min: [-4.0, 0.0, -1.0], max: [0.0, 30.0, 10.0]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: gate_steel, min: [140.0, 0.0, -1.0], max: [143.0, 30.0, 10.0]}

    # The vessel: 110 m from x = 15, superstructure aft, hatch covers and cell guides forward.
    - {name: hull, type: hull, class: vessel, material: hull_red, stern_keel: [15.0, 15.0, 1.2], yaw_deg: 0.5,
       length: 110.0, beam: 19.0, depth: 8.5, bow_fraction: 0.22, bilge_exponent: 7.0, sheer: 0.5}
    - {name: superstructure, type: box, class: vessel, material: house_white, min: [18.0, 8.0, 9.7], max: [30.0, 22.0, 20.0]}
    - {name: wheelhouse, type: box, class: vessel, material: house_white, min: [24.0, 6.5, 20.0], max: [30.0, 23.5, 22.5]}
    - {name: funnel, type: box, class: vessel, material: funnel_blue, min: [19.0, 13.0, 20.0], max: [22.0, 17.0, 25.0]}
    - {name: hatch_cover, type: box, class: vessel, material: hatch_grey, min: [34.0, 8.5, 9.7], max: [46.0, 21.5, 10.9],
       repeat: {count: 6, offset: [13.5, 0.0, 0.0]}}
    - {name: cell_guide, type: box, class: vessel, material: hatch_grey, min: [46.3, 8.0, 9.7], max: [47.1, 22.0, 14.5],
       repeat: {count: 6, offset: [13.5, 0.0, 0.0]}}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [18.0, 13.8, 0.0], max: [19.4, 16.2, 1.2],
       repeat: {count: 13, offset: [8.0, 0.0, 0.0]}}

    # Rail cranes on both quays (seen above the walls), a generator, cable drums, a cabin.
    - {name: quay_crane_s, type: box, class: unknown, material: crane_green, min: [50.0, -3.5, 10.0], max: [52.0, -1.5, 26.0]}
    - {name: quay_jib_s, type: box, class: unknown, material: crane_green, min: [50.5, -3.0, 26.0], max: [51.5, 12.0, 27.0]}
    - {name: quay_crane_n, type: box, class: unknown, material: crane_green, min: [95.0, 31.5, 10.0], max: [97.0, 33.5, 24.0]}
    - {name: genset, type: box, class: unknown, material: genset_orange, movable: true, min: [8.0, 24.0, 0.0], max: [12.0, 26.0, 2.2]}
    - {name: cable_drum, type: cylinder, class: unknown, material: drum_wood, movable: true, base: [130.0, 5.0, 0.0], radius: 0.9, height: 1.0, segments: 16,
       repeat: {count: 3, offset: [0.0, 2.5, 0.0]}}
    - {name: welding_cabin, type: box, class: unknown, material: cabin_grey, movable: true, min: [128.0, 22.0, 0.0], max: [131.0, 25.0, 2.5]}
