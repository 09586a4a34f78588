# A training scene (semex dataset --scene): a narrow 85 x 20 m dock with walls of yellow
# brick over a concrete footing, holding a 58 m research vessel with a white hull, a large
# superstructure forward, an A-frame over the open aft deck and an orange lifeboat; a
# scissor lift, a telehandler, pallets of paint tins and a skip on the floor; a low, cold
# winter sun and a pale sky. Randomised per image as the default scene. Not the test scene
# nor the validation dock.
scene:
  name: dock_research_vessel
  workspace: {min: [0.0, 0.0, 0.0], max: [85.0, 20.0, 8.0]}
  default_viewpoint: {position: [8.0, 2.5, 3.0], yaw_deg: 15.0}
  lighting:
    sun_azimuth_deg: 20.0
    sun_elevation_deg: 15.0
    sun_colour: [235, 240, 255]
    sun_intensity: 0.7
    ambient: [165, 170, 185]
    sky_zenith_colour: [140, 165, 200]
    sky_horizon_colour: [215, 222, 232]
    haze_density: 0.007
    haze_colour: [215, 222, 232]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:  {base_colour: [105, 100, 96], secondary_colour: [70, 66, 62], texture: concrete, texture_scale: 1.2, roughness: 0.95}
    yellow_brick: {base_colour: [200, 175, 110], secondary_colour: [150, 140, 120], texture: brick, texture_scale: 0.5, roughness: 0.9}
    footing:     {base_colour: [140, 138, 132], secondary_colour: [95, 92, 88], texture: concrete, texture_scale: 2.0, roughness: 0.9}
    gate_steel:  {base_colour: [60, 70, 90], secondary_colour: [130, 75, 40], texture: rust, texture_scale: 1.5, roughness: 0.6}
    hull_white:  {base_colour: [232, 232, 228], secondary_colour: [150, 110, 80], texture: rust, texture_scale: 1.5, roughness: 0.4,
                  band_below_z: 2.8, band_colour: [35, 60, 120]}
    house_white: {base_colour: [240, 240, 238], texture: paint, texture_scale: 1.0, roughness: 0.4}
    deck_green:  {base_colour: [60, 100, 70], texture: metal, texture_scale: 1.0, roughness: 0.6}
    frame_yellow: {base_colour: [230, 190, 40], secondary_colour: [120, 80, 40], texture: rust, texture_scale: 0.6, roughness: 0.5}
    lifeboat_orange: {base_colour: [240, 120, 20], texture: paint, texture_scale: 0.8, roughness: 0.4}
    keel_block:  {base_colour: [125, 100, 78], secondary_colour: [75, 58, 42], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    lift_blue:   {base_colour: [40, 80, 170], texture: paint, texture_scale: 0.8, roughness: 0.5}
    tele_yellow: {base_colour: [225, 185, 30], texture: paint, texture_scale: 0.8, roughness: 0.5}
    tins_mixed:  {base_colour: [170, 60, 60], secondary_colour: [60, 60, 160], texture: brick, texture_scale: 0.2, roughness: 0.6}
    skip_steel:  {base_colour: [90, 110, 90], secondary_colour: [130, 80, 45], texture: rust, texture_scale: 0.8, roughness: 0.6}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [90.0, 25.0, 0.0]}
    - {name: south_footing, type: box, class: harbor_wall, material: footing, min: [-5.0, -4.0, -1.0], max: [90.0, 0.3, 1.8]}
    - {name: south_wall, type: box, class: harbor_wall, material: yellow_brick, min: [-5.0, -4.0, 1.8], max: [90.0, 0.0, 7.5]}
    - {name: north_footing, type: box, class: harbor_wall, material: footing, min: [-5.0, 19.7, -1.0], max: [90.0, 24.0, 1.8]}
    - {name: north_wall, type: box, class: harbor_wall, material: yellow_brick, min: [-5.0, 20.0, 1.8], max: [90.0, 24.0, 7.5]}
    - {name: head_wall,  type: box, class: harbor_wall, material: yellow_brick, min: [-4.0, 0.0, -1.0], max: [0.0, 20.0, 7.5]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: gate_steel, min: [85.0, 0.0, -1.0], max: [88.0, 20.0, 7.5]}

    # The vessel: 58 m from x = 12, superstructure forward, A-frame aft, lifeboat on the side.
    - {name: hull, type: hull, class: vessel, material: hull_white, stern_keel: [12.0, 10.0, 1.0], yaw_deg: -1.0,
       length: 58.0, beam: 12.0, depth: 5.5, bow_fraction: 0.35, bilge_exponent: 3.5, sheer: 1.0}
    - {name: aft_deck, type: box, class: vessel, material: deck_green, min: [12.5, 5.5, 6.5], max: [34.0, 14.5, 6.7]}
    - {name: superstructure, type: box, class: vessel, material: house_white, min: [34.0, 5.0, 6.5], max: [56.0, 15.0, 11.5]}
    - {name: bridge, type: box, class: vessel, material: house_white, min: [48.0, 4.5, 11.5], max: [55.0, 15.5, 14.0]}
    - {name: mast, type: cylinder, class: vessel, material: house_white, base: [46.0, 10.0, 11.5], radius: 0.3, height: 7.0, segments: 8}
    - {name: a_frame_leg, type: box, class: vessel, material: frame_yellow, min: [13.0, 5.5, 6.7], max: [13.8, 6.3, 14.0],
       repeat: {count: 2, offset: [0.0, 8.2, 0.0]}}
    - {name: a_frame_top, type: box, class: vessel, material: frame_yellow, min: [13.0, 5.5, 14.0], max: [13.8, 14.5, 14.8]}
    - {name: lifeboat, type: box, class: vessel, material: lifeboat_orange, min: [38.0, 3.6, 8.5], max: [45.0, 5.0, 10.0]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [14.0, 9.0, 0.0], max: [15.2, 11.0, 1.0],
       repeat: {count: 8, offset: [6.5, 0.0, 0.0]}}

    # A scissor lift and a telehandler beside the hull, pallets of paint tins, a skip.
    - {name: scissor_lift, type: box, class: unknown, material: lift_blue, movable: true, min: [25.0, 1.5, 0.0], max: [27.5, 2.7, 5.0]}
    - {name: telehandler, type: box, class: unknown, material: tele_yellow, movable: true, min: [60.0, 16.0, 0.0], max: [65.0, 18.2, 2.5]}
    - {name: tele_boom, type: box, class: unknown, material: tele_yellow, movable: true, min: [56.0, 16.8, 2.5], max: [62.0, 17.4, 3.2]}
    - {name: paint_tins, type: box, class: unknown, material: tins_mixed, movable: true, min: [4.0, 15.0, 0.0], max: [5.2, 16.0, 1.1],
       repeat: {count: 4, offset: [1.5, 0.0, 0.0]}}
    - {name: skip, type: box, class: unknown, material: skip_steel, movable: true, min: [74.0, 2.0, 0.0], max: [78.0, 4.0, 1.6]}
