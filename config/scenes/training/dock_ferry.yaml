# A training scene (semex dataset --scene): a graving dock of 115 x 28 m with walls of dressed
# granite under a concrete coping, holding a 78 m ro-ro ferry whose white superstructure
# runs over most of its length above a blue hull, a stern ramp and two funnels; side shores
# from the walls to the hull, a mobile crane, pallets and a forklift on the floor; warm,
# high afternoon sun. Randomised per image as the default scene. Not the test scene
# (scenes/shipyard_test.yaml) nor the validation dock (scenes/validation/).
scene:
  name: dock_ferry
  workspace: {min: [0.0, 0.0, 0.0], max: [115.0, 28.0, 8.0]}
  default_viewpoint: {position: [12.0, 3.0, 3.0], yaw_deg: 20.0}
  lighting:
    sun_azimuth_deg: 230.0
    sun_elevation_deg: 55.0
    sun_colour: [255, 238, 210]
    sun_intensity: 0.9
    ambient: [160, 160, 170]
    sky_zenith_colour: [80, 125, 195]
    sky_horizon_colour: [190, 205, 225]
    haze_density: 0.004
    haze_colour: [190, 205, 225]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:  {base_colour: [150, 145, 135], secondary_colour: [95, 90, 82], texture: concrete, texture_scale: 1.5, roughness: 0.95}
    granite:     {base_colour: [120, 118, 115], secondary_colour: [170, 165, 160], texture: brick, texture_scale: 2.2, roughness: 0.9}
    coping:      {base_colour: [200, 196, 188], secondary_colour: [140, 136, 128], texture: concrete, texture_scale: 3.0, roughness: 0.9}
    caisson:     {base_colour: [60, 62, 66], secondary_colour: [150, 85, 45], texture: rust, texture_scale: 1.5, roughness: 0.6}
    hull_paint:  {base_colour: [30, 60, 140], secondary_colour: [120, 70, 40], texture: paint, texture_scale: 2.0, roughness: 0.4,
                  band_below_z: 3.0, band_colour: [140, 35, 30]}
    house_white: {base_colour: [240, 240, 236], secondary_colour: [160, 160, 155], texture: paint, texture_scale: 1.0, roughness: 0.4}
    window_band: {base_colour: [40, 50, 60], texture: metal, texture_scale: 0.8, roughness: 0.2}
    funnel_paint: {base_colour: [200, 40, 35], secondary_colour: [30, 30, 30], texture: paint, texture_scale: 1.0, roughness: 0.5}
    ramp_steel:  {base_colour: [100, 100, 95], secondary_colour: [140, 80, 40], texture: rust, texture_scale: 1.0, roughness: 0.6}
    keel_block:  {base_colour: [125, 100, 75], secondary_colour: [75, 58, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    timber:      {base_colour: [150, 115, 75], secondary_colour: [100, 75, 50], texture: brick, texture_scale: 0.3, roughness: 1.0}
    crane_orange: {base_colour: [230, 120, 30], secondary_colour: [60, 60, 60], texture: paint, texture_scale: 1.0, roughness: 0.5}
    forklift_yellow: {base_colour: [235, 200, 30], texture: paint, texture_scale: 0.8, roughness: 0.5}
    pallet_wood: {base_colour: [170, 140, 95], texture: concrete, texture_scale: 0.3, roughness: 1.0}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [120.0, 33.0, 0.0]}
    - {name: south_wall, type: box, class: harbor_wall, material: granite, min: [-5.0, -4.0, -1.0], max: [120.0, 0.0, 7.0]}
    - {name: south_coping, type: box, class: harbor_wall, material: coping, min: [-5.0, -4.0, 7.0], max: [120.0, 0.4, 7.8]}
    - {name: north_wall, type: box, class: harbor_wall, material: granite, min: [-5.0, 28.0, -1.0], max: [120.0, 32.0, 7.0]}
    - {name: north_coping, type: box, class: harbor_wall, material: coping, min: [-5.0, 27.6, 7.0], max: [120.0, 32.0, 7.8]}
    - {name: head_wall,  type: box, class: harbor_wall, material: granite, min: [-4.0, 0.0, -1.0], max: [0.0, 28.0, 7.8]}
    - {name: caisson,    type: box, class: harbor_wall, material: caisson, min: [115.0, 0.0, -1.0], max: [118.0, 28.0, 7.8]}

    # The vessel: 78 m from x = 18, a ferry: white superstructure decks over most of its
    # length, a window band, two funnels aft and a stern ramp.
    - {name: hull, type: hull, class: vessel, material: hull_paint, stern_keel: [18.0, 14.0, 1.0], yaw_deg: 1.0,
       length: 78.0, beam: 17.0, depth: 6.0, bow_fraction: 0.3, bilge_exponent: 5.0, sheer: 0.3}
    - {name: deck_house_1, type: box, class: vessel, material: house_white, min: [22.0, 6.5, 7.0], max: [80.0, 21.5, 9.6]}
    - {name: window_band, type: box, class: vessel, material: window_band, min: [24.0, 6.3, 9.6], max: [78.0, 21.7, 10.4]}
    - {name: deck_house_2, type: box, class: vessel, material: house_white, min: [26.0, 7.5, 10.4], max: [74.0, 20.5, 12.6]}
    - {name: bridge_deck, type: box, class: vessel, material: house_white, min: [64.0, 6.0, 12.6], max: [72.0, 22.0, 14.8]}
    - {name: funnel, type: box, class: vessel, material: funnel_paint, min: [32.0, 9.0, 12.6], max: [35.0, 12.0, 17.0],
       repeat: {count: 2, offset: [0.0, 7.0, 0.0]}}
    - {name: stern_ramp, type: box, class: vessel, material: ramp_steel, min: [16.5, 8.0, 4.5], max: [18.5, 20.0, 7.0]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [21.0, 12.8, 0.0], max: [22.4, 15.2, 1.0],
       repeat: {count: 9, offset: [7.5, 0.0, 0.0]}}
    - {name: shore_s, type: box, class: unknown, material: timber, min: [0.0, 0.0, 3.6], max: [0.3, 6.0, 3.9],
       repeat: {count: 6, offset: [10.0, 0.0, 0.0]}}
    - {name: shore_n, type: box, class: unknown, material: timber, min: [0.0, 22.0, 3.6], max: [0.3, 28.0, 3.9],
       repeat: {count: 6, offset: [10.0, 0.0, 0.0]}}

    # A mobile crane on the floor near the bow, a forklift and pallets by the head wall.
    - {name: crane_body, type: box, class: unknown, material: crane_orange, movable: true, min: [100.0, 22.0, 0.0], max: [108.0, 26.0, 3.2]}
    - {name: crane_jib, type: box, class: unknown, material: crane_orange, movable: true, min: [97.0, 23.5, 3.2], max: [99.0, 24.5, 16.0]}
    - {name: forklift, type: box, class: unknown, material: forklift_yellow, movable: true, min: [5.0, 20.0, 0.0], max: [7.5, 21.3, 2.2]}
    - {name: pallets, type: box, class: unknown, material: pallet_wood, movable: true, min: [3.0, 4.0, 0.0], max: [4.2, 5.0, 0.9],
       repeat: {count: 5, offset: [1.6, 0.0, 0.0]}}
