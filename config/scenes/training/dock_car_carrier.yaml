# A training scene (semex dataset --scene): a long 150 x 34 m dock with walls of dark basalt
# blocks over a pale concrete plinth and a concrete coping, holding a 130 m car carrier: a
# short bow, slab sides rising as a white box over almost the whole length above a navy
# hull, a small bridge on top forward and a side ramp aft; a crawler crane, a row of vans,
# shipping containers and hose reels on the floor; a low, orange morning sun. Randomised per
# image as the default scene. Not the test scene nor the validation dock.
scene:
  name: dock_car_carrier
  workspace: {min: [0.0, 0.0, 0.0], max: [150.0, 34.0, 8.0]}
  default_viewpoint: {position: [10.0, 3.0, 3.0], yaw_deg: 20.0}
  lighting:
    sun_azimuth_deg: 95.0
    sun_elevation_deg: 12.0
    sun_colour: [255, 200, 150]
    sun_intensity: 0.85
    ambient: [150, 135, 130]
    sky_zenith_colour: [110, 120, 175]
    sky_horizon_colour: [240, 190, 150]
    haze_density: 0.006
    haze_colour: [230, 190, 160]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:  {base_colour: [85, 82, 80], secondary_colour: [55, 52, 50], texture: concrete, texture_scale: 1.8, roughness: 0.95}
    basalt:      {base_colour: [62, 62, 66], secondary_colour: [95, 95, 98], texture: brick, texture_scale: 1.4, roughness: 0.9}
    plinth:      {base_colour: [175, 170, 160], secondary_colour: [120, 115, 108], texture: concrete, texture_scale: 3.0, roughness: 0.9}
    coping:      {base_colour: [190, 185, 175], texture: concrete, texture_scale: 1.0, roughness: 0.9}
    gate_steel:  {base_colour: [120, 60, 40], secondary_colour: [70, 45, 35], texture: rust, texture_scale: 2.0, roughness: 0.6}
    hull_navy:   {base_colour: [30, 40, 80], secondary_colour: [110, 70, 50], texture: rust, texture_scale: 3.0, roughness: 0.5,
                  band_below_z: 3.5, band_colour: [140, 40, 35]}
    box_white:   {base_colour: [236, 236, 230], secondary_colour: [170, 160, 150], texture: metal, texture_scale: 4.0, roughness: 0.4}
    bridge_white: {base_colour: [245, 245, 240], texture: paint, texture_scale: 1.0, roughness: 0.4}
    ramp_grey:   {base_colour: [110, 112, 115], secondary_colour: [140, 90, 50], texture: rust, texture_scale: 1.0, roughness: 0.6}
    keel_block:  {base_colour: [120, 98, 76], secondary_colour: [72, 56, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    crawler_red: {base_colour: [200, 40, 30], secondary_colour: [90, 60, 40], texture: rust, texture_scale: 0.8, roughness: 0.5}
    van_white:   {base_colour: [225, 228, 230], texture: paint, texture_scale: 0.8, roughness: 0.4}
    box_blue:    {base_colour: [40, 70, 140], secondary_colour: [120, 80, 50], texture: rust, texture_scale: 1.0, roughness: 0.6}
    box_brown:   {base_colour: [120, 70, 40], secondary_colour: [80, 50, 30], texture: rust, texture_scale: 1.0, roughness: 0.6}
    reel_green:  {base_colour: [60, 120, 60], texture: paint, texture_scale: 0.5, roughness: 0.6}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [155.0, 39.0, 0.0]}
    - {name: south_plinth, type: box, class: harbor_wall, material: plinth, min: [-5.0, -4.0, -1.0], max: [155.0, 0.4, 1.2]}
    - {name: south_wall, type: box, class: harbor_wall, material: basalt, min: [-5.0, -4.0, 1.2], max: [155.0, 0.0, 9.2]}
    - {name: south_coping, type: box, class: harbor_wall, material: coping, min: [-5.0, -4.0, 9.2], max: [155.0, 0.3, 9.8]}
    - {name: north_plinth, type: box, class: harbor_wall, material: plinth, min: [-5.0, 33.6, -1.0], max: [155.0, 38.0, 1.2]}
    - {name: north_wall, type: box, class: harbor_wall, material: basalt, min: [-5.0, 34.0, 1.2], max: [155.0, 38.0, 9.2]}
    - {name: north_coping, type: box, class: harbor_wall, material: coping, min: [-5.0, 33.7, 9.2], max: [155.0, 38.0, 9.8]}
    - {name: head_wall,  type: box, class: harbor_wall, material: basalt, min: [-4.0, 0.0, -1.0], max: [0.0, 34.0, 9.8]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: gate_steel, min: [150.0, 0.0, -1.0], max: [153.0, 34.0, 9.8]}

    # The car carrier: 130 m from x = 10, the white box from near the stern to near the bow.
    - {name: hull, type: hull, class: vessel, material: hull_navy, stern_keel: [10.0, 17.0, 1.2], yaw_deg: 0.5,
       length: 130.0, beam: 22.0, depth: 7.0, bow_fraction: 0.2, bilge_exponent: 5.0, sheer: 0.4}
    - {name: car_deck_box, type: box, class: vessel, material: box_white, min: [12.0, 6.3, 8.2], max: [122.0, 27.7, 24.0]}
    - {name: bridge, type: box, class: vessel, material: bridge_white, min: [104.0, 7.0, 24.0], max: [114.0, 27.0, 27.0]}
    - {name: funnel, type: box, class: vessel, material: box_blue, min: [22.0, 14.5, 24.0], max: [27.0, 19.5, 29.0]}
    - {name: side_ramp, type: box, class: vessel, material: ramp_grey, min: [28.0, 5.5, 8.5], max: [40.0, 6.3, 14.0]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [13.0, 16.0, 0.0], max: [14.4, 18.0, 1.2],
       repeat: {count: 14, offset: [8.0, 0.0, 0.0]}}

    # A crawler crane by the north wall, vans and containers on the south side, hose reels.
    - {name: crawler_body, type: box, class: unknown, material: crawler_red, movable: true, min: [70.0, 29.0, 0.0], max: [77.0, 33.0, 3.5]}
    - {name: crawler_jib, type: box, class: unknown, material: crawler_red, movable: true, min: [72.5, 30.5, 3.5], max: [73.5, 31.5, 20.0]}
    - {name: vans, type: box, class: unknown, material: van_white, movable: true, min: [45.0, 1.5, 0.0], max: [50.5, 3.5, 2.4],
       repeat: {count: 4, offset: [7.0, 0.0, 0.0]}}
    - {name: container_blue, type: box, class: unknown, material: box_blue, movable: true, min: [128.0, 1.0, 0.0], max: [134.06, 3.44, 2.59]}
    - {name: container_brown, type: box, class: unknown, material: box_brown, movable: true, min: [128.0, 1.0, 2.59], max: [134.06, 3.44, 5.18]}
    - {name: hose_reels, type: cylinder, class: unknown, material: reel_green, movable: true, base: [5.0, 30.0, 0.0], radius: 0.7, height: 1.2,
       repeat: {count: 3, offset: [2.0, 0.0, 0.0]}}
