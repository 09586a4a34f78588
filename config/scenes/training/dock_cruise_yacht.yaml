# A training scene (semex dataset --scene): a short 90 x 22 m dock with low 4.5 m walls of
# pale sandstone under a granite coping, so that much of each view is sky and the far quay,
# holding a 68 m motor yacht: a dark blue hull, four white decks stepping back towards the
# bow, a band of dark windows on each, a radar mast and a tender on the aft deck; an aerial
# work platform, a paint booth tent, trestles and a fuel bowser on the floor; a bright, high
# summer sun in a deep blue sky. Randomised per image as the default scene. Not the test
# scene nor the validation dock.
scene:
  name: dock_cruise_yacht
  workspace: {min: [0.0, 0.0, 0.0], max: [90.0, 22.0, 8.0]}
  default_viewpoint: {position: [7.0, 2.5, 3.0], yaw_deg: 20.0}
  lighting:
    sun_azimuth_deg: 160.0
    sun_elevation_deg: 72.0
    sun_colour: [255, 252, 240]
    sun_intensity: 1.1
    ambient: [140, 150, 170]
    sky_zenith_colour: [35, 80, 190]
    sky_horizon_colour: [150, 185, 230]
    haze_density: 0.002
    haze_colour: [160, 190, 230]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:  {base_colour: [175, 168, 155], secondary_colour: [125, 118, 108], texture: concrete, texture_scale: 2.0, roughness: 0.95}
    sandstone:   {base_colour: [210, 185, 140], secondary_colour: [170, 145, 105], texture: brick, texture_scale: 1.2, roughness: 0.9}
    granite:     {base_colour: [120, 118, 120], secondary_colour: [80, 78, 80], texture: concrete, texture_scale: 0.6, roughness: 0.8}
    far_quay:    {base_colour: [150, 145, 140], secondary_colour: [105, 100, 95], texture: concrete, texture_scale: 3.0, roughness: 0.9}
    gate_steel:  {base_colour: [50, 60, 70], secondary_colour: [120, 75, 40], texture: rust, texture_scale: 1.5, roughness: 0.6}
    hull_blue:   {base_colour: [20, 35, 80], texture: paint, texture_scale: 1.0, roughness: 0.2,
                  band_below_z: 2.2, band_colour: [150, 30, 30]}
    deck_white:  {base_colour: [245, 245, 242], texture: paint, texture_scale: 1.0, roughness: 0.3}
    window_dark: {base_colour: [30, 35, 45], texture: metal, texture_scale: 2.0, roughness: 0.1}
    tender_grey: {base_colour: [190, 195, 200], texture: paint, texture_scale: 0.8, roughness: 0.4}
    keel_block:  {base_colour: [118, 96, 74], secondary_colour: [72, 56, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    platform_orange: {base_colour: [235, 130, 30], texture: paint, texture_scale: 0.8, roughness: 0.5}
    tent_white:  {base_colour: [230, 232, 235], secondary_colour: [200, 200, 205], texture: concrete, texture_scale: 0.5, roughness: 0.9}
    trestle_wood: {base_colour: [160, 120, 75], texture: brick, texture_scale: 0.3, roughness: 1.0}
    bowser_green: {base_colour: [40, 120, 50], texture: paint, texture_scale: 0.8, roughness: 0.5}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [95.0, 27.0, 0.0]}
    - {name: south_wall, type: box, class: harbor_wall, material: sandstone, min: [-5.0, -4.0, -1.0], max: [95.0, 0.0, 4.0]}
    - {name: south_coping, type: box, class: harbor_wall, material: granite, min: [-5.0, -4.0, 4.0], max: [95.0, 0.2, 4.5]}
    - {name: north_wall, type: box, class: harbor_wall, material: sandstone, min: [-5.0, 22.0, -1.0], max: [95.0, 26.0, 4.0]}
    - {name: north_coping, type: box, class: harbor_wall, material: granite, min: [-5.0, 21.8, 4.0], max: [95.0, 26.0, 4.5]}
    - {name: head_wall,  type: box, class: harbor_wall, material: sandstone, min: [-4.0, 0.0, -1.0], max: [0.0, 22.0, 4.5]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: gate_steel, min: [90.0, 0.0, -1.0], max: [93.0, 22.0, 4.5]}
    # The quays around the dock, seen over its low walls.
    - {name: south_quay_wall, type: box, class: harbor_wall, material: far_quay, min: [-20.0, -40.0, -1.0], max: [110.0, -36.0, 9.0]}
    - {name: north_quay_wall, type: box, class: harbor_wall, material: far_quay, min: [-20.0, 58.0, -1.0], max: [110.0, 62.0, 9.0]}

    # The yacht: 68 m from x = 10, four decks stepping back, windows, a mast and a tender.
    - {name: hull, type: hull, class: vessel, material: hull_blue, stern_keel: [10.0, 11.0, 1.0], yaw_deg: 0.5,
       length: 68.0, beam: 12.0, depth: 5.0, bow_fraction: 0.4, bilge_exponent: 2.5, sheer: 1.2}
    - {name: deck1, type: box, class: vessel, material: deck_white, min: [14.0, 5.6, 6.0], max: [62.0, 16.4, 8.6]}
    - {name: deck2, type: box, class: vessel, material: deck_white, min: [20.0, 6.2, 8.6], max: [58.0, 15.8, 11.2]}
    - {name: deck3, type: box, class: vessel, material: deck_white, min: [27.0, 6.8, 11.2], max: [54.0, 15.2, 13.6]}
    - {name: deck4, type: box, class: vessel, material: deck_white, min: [34.0, 7.5, 13.6], max: [50.0, 14.5, 15.8]}
    - {name: windows1, type: box, class: vessel, material: window_dark, min: [16.0, 5.5, 7.0], max: [60.0, 16.5, 8.0]}
    - {name: windows2, type: box, class: vessel, material: window_dark, min: [22.0, 6.1, 9.6], max: [56.0, 15.9, 10.6]}
    - {name: windows3, type: box, class: vessel, material: window_dark, min: [29.0, 6.7, 12.0], max: [52.0, 15.3, 13.0]}
    - {name: radar_mast, type: cylinder, class: vessel, material: deck_white, base: [42.0, 11.0, 15.8], radius: 0.4, height: 5.0, segments: 10}
    - {name: tender, type: box, class: vessel, material: tender_grey, min: [15.0, 8.5, 8.6], max: [19.5, 11.5, 10.0]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [13.0, 10.0, 0.0], max: [14.4, 12.0, 1.0],
       repeat: {count: 9, offset: [6.5, 0.0, 0.0]}}

    # An aerial work platform, a paint tent, trestles and a fuel bowser.
    - {name: work_platform, type: box, class: unknown, material: platform_orange, movable: true, min: [30.0, 2.0, 0.0], max: [33.0, 3.5, 6.0]}
    - {name: paint_tent, type: box, class: unknown, material: tent_white, movable: true, min: [70.0, 16.0, 0.0], max: [78.0, 21.0, 3.5]}
    - {name: trestles, type: box, class: unknown, material: trestle_wood, movable: true, min: [4.0, 2.0, 0.0], max: [6.5, 2.8, 1.0],
       repeat: {count: 3, offset: [0.0, 1.6, 0.0]}}
    - {name: fuel_bowser, type: box, class: unknown, material: bowser_green, movable: true, min: [82.0, 3.0, 0.0], max: [86.5, 5.2, 2.5]}
