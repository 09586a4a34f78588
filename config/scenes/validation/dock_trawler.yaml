# A second validation scene (semex dataset --split val --scene), written on 2026-12-20
# before any model was scored on it: with the tanker dock it chooses between
# runs (docs/models/training_log.md, "Choosing between runs"). No training run renders it, and it is
# neither a training dock nor the test dock.
# A 95 x 24 m fishing-harbour graving dock: walls of dark brick over a concrete footing, a
# stepped concrete head, a steel caisson gate; a 62 m stern trawler, dark red over a black
# boot-topping, a white wheelhouse forward, a stern gantry (A-frame) and a mast; keel
# blocks, scaffold towers against the hull, net reels, pallets and a mobile crane on the
# floor; a high midday sun from the south through light warm haze. Randomised per image as
# the other docks.
scene:
  name: dock_trawler
  workspace: {min: [0.0, 0.0, 0.0], max: [95.0, 24.0, 7.0]}
  default_viewpoint: {position: [8.0, 3.0, 2.5], yaw_deg: 20.0}
  lighting:
    sun_azimuth_deg: 180.0
    sun_elevation_deg: 62.0
    sun_colour: [255, 246, 228]
    sun_intensity: 0.95
    ambient: [155, 150, 145]
    sky_zenith_colour: [80, 125, 185]
    sky_horizon_colour: [220, 212, 200]
    haze_density: 0.010
    haze_colour: [222, 214, 200]
    exposure: 0.95
    shadows: true

  materials:
    dock_floor:   {base_colour: [118, 114, 106], secondary_colour: [78, 74, 70], texture: concrete, texture_scale: 2.0, roughness: 0.9}
    brick_wall:   {base_colour: [105, 58, 45], secondary_colour: [150, 140, 125], texture: brick, texture_scale: 1.2, roughness: 0.9}
    footing:      {base_colour: [150, 148, 140], secondary_colour: [95, 92, 88], texture: concrete, texture_scale: 3.0, roughness: 0.9}
    head_steps:   {base_colour: [170, 166, 158], secondary_colour: [110, 106, 100], texture: concrete, texture_scale: 2.0, roughness: 0.9}
    caisson:      {base_colour: [55, 60, 62], secondary_colour: [130, 75, 40], texture: rust, texture_scale: 1.8, roughness: 0.6}
    hull_paint:   {base_colour: [120, 30, 30], secondary_colour: [90, 60, 40], texture: rust, texture_scale: 2.0, roughness: 0.5,
                   band_below_z: 2.8, band_colour: [28, 28, 30]}
    house_white:  {base_colour: [232, 232, 228], texture: paint, texture_scale: 1.2, roughness: 0.5}
    gantry_orange: {base_colour: [220, 120, 30], secondary_colour: [110, 70, 40], texture: rust, texture_scale: 0.8, roughness: 0.5}
    keel_block:   {base_colour: [100, 80, 60], secondary_colour: [60, 50, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    scaffold:     {base_colour: [175, 178, 182], texture: metal, texture_scale: 0.5, roughness: 0.4}
    reel_green:   {base_colour: [40, 110, 80], secondary_colour: [30, 60, 50], texture: paint, texture_scale: 0.6, roughness: 0.7}
    pallet_wood:  {base_colour: [170, 135, 90], secondary_colour: [120, 90, 60], texture: concrete, texture_scale: 0.3, roughness: 1.0}
    crane_yellow: {base_colour: [225, 190, 40], secondary_colour: [110, 90, 40], texture: metal, texture_scale: 1.0, roughness: 0.5}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [100.0, 29.0, 0.0]}
    - {name: south_footing, type: box, class: harbor_wall, material: footing, min: [-5.0, -4.0, -1.0], max: [100.0, 0.0, 1.5]}
    - {name: south_wall, type: box, class: harbor_wall, material: brick_wall, min: [-5.0, -4.0, 1.5], max: [100.0, 0.0, 7.0]}
    - {name: north_footing, type: box, class: harbor_wall, material: footing, min: [-5.0, 24.0, -1.0], max: [100.0, 28.0, 1.5]}
    - {name: north_wall, type: box, class: harbor_wall, material: brick_wall, min: [-5.0, 24.0, 1.5], max: [100.0, 28.0, 7.0]}
    # The dock head in three steps, each 1.2 m back and 2.3 m up.
    - {name: head_step_1, type: box, class: harbor_wall, material: head_steps, min: [-1.2, 0.0, -1.0], max: [0.0, 24.0, 2.3]}
    - {name: head_step_2, type: box, class: harbor_wall, material: head_steps, min: [-2.4, 0.0, -1.0], max: [-1.2, 24.0, 4.6]}
    - {name: head_step_3, type: box, class: harbor_wall, material: head_steps, min: [-4.0, 0.0, -1.0], max: [-2.4, 24.0, 7.0]}
    - {name: caisson_gate, type: box, class: harbor_wall, material: caisson, min: [95.0, 0.0, -1.0], max: [98.0, 24.0, 7.0]}

    # The trawler: 62 m from x = 18, wheelhouse forward, gantry over the stern ramp.
    - {name: hull, type: hull, class: vessel, material: hull_paint, stern_keel: [18.0, 12.0, 1.0], yaw_deg: 1.5,
       length: 62.0, beam: 13.0, depth: 6.5, bow_fraction: 0.3, bilge_exponent: 3.5, sheer: 0.9}
    - {name: shelter_deck, type: box, class: vessel, material: hull_paint, min: [24.0, 7.5, 7.5], max: [66.0, 16.5, 10.0]}
    - {name: wheelhouse, type: box, class: vessel, material: house_white, min: [58.0, 8.5, 10.0], max: [68.0, 15.5, 13.5]}
    - {name: bridge, type: box, class: vessel, material: house_white, min: [62.0, 9.0, 13.5], max: [67.0, 15.0, 15.5]}
    - {name: mast, type: cylinder, class: vessel, material: house_white, base: [64.0, 12.0, 15.5], radius: 0.25, height: 6.0}
    - {name: gantry_post_s, type: box, class: vessel, material: gantry_orange, min: [19.0, 7.2, 7.5], max: [20.0, 8.2, 15.0]}
    - {name: gantry_post_n, type: box, class: vessel, material: gantry_orange, min: [19.0, 15.8, 7.5], max: [20.0, 16.8, 15.0]}
    - {name: gantry_beam, type: box, class: vessel, material: gantry_orange, min: [18.8, 7.0, 15.0], max: [20.2, 17.0, 16.0]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [21.0, 11.0, 0.0], max: [22.2, 13.0, 1.0],
       repeat: {count: 8, offset: [6.5, 0.0, 0.0]}}

    # Floor clutter: scaffold towers beside the hull, net reels, pallets, a mobile crane.
    - {name: scaffold_s, type: box, class: unknown, material: scaffold, min: [30.0, 3.2, 0.0], max: [31.2, 4.4, 6.0],
       repeat: {count: 4, offset: [9.0, 0.0, 0.0]}}
    - {name: scaffold_n, type: box, class: unknown, material: scaffold, min: [34.0, 19.6, 0.0], max: [35.2, 20.8, 6.0],
       repeat: {count: 3, offset: [11.0, 0.0, 0.0]}}
    - {name: net_reel, type: cylinder, class: unknown, material: reel_green, movable: true, base: [80.0, 3.0, 0.0], radius: 1.1, height: 1.6,
       repeat: {count: 3, offset: [3.0, 0.0, 0.0]}}
    - {name: pallets, type: box, class: unknown, material: pallet_wood, movable: true, min: [6.0, 19.0, 0.0], max: [8.4, 21.0, 0.9],
       repeat: {count: 3, offset: [3.2, 0.0, 0.0]}}
    - {name: crane_body, type: box, class: unknown, material: crane_yellow, movable: true, min: [78.0, 17.0, 0.0], max: [86.0, 20.5, 2.8]}
    - {name: crane_boom, type: box, class: unknown, material: crane_yellow, movable: true, min: [72.0, 18.3, 2.8], max: [80.0, 19.2, 3.6]}
