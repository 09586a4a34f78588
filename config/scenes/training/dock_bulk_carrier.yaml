# A training scene (semex dataset --scene): a large dry dock of 170 x 36 m with stepped
# (altar) side walls, holding a 130 m bulk carrier with hatch covers and deck cranes and its
# superstructure aft; mobile cranes and stacked material on the dock floor; low, hazy sun.
# Randomised per image as the default scene. Not the test scene (scenes/shipyard_test.yaml).
scene:
  name: dock_bulk_carrier
  workspace: {min: [0.0, 0.0, 0.0], max: [170.0, 36.0, 9.0]}
  default_viewpoint: {position: [15.0, 4.0, 3.0], yaw_deg: 25.0}
  lighting:
    sun_azimuth_deg: 200.0
    sun_elevation_deg: 24.0
    sun_colour: [255, 230, 200]
    sun_intensity: 1.0
    ambient: [145, 150, 160]
    sky_zenith_colour: [80, 120, 180]
    sky_horizon_colour: [210, 210, 215]
    haze_density: 0.01
    haze_colour: [210, 210, 215]
    exposure: 1.05
    shadows: true

  materials:
    dock_floor:  {base_colour: [170, 165, 150], secondary_colour: [100, 95, 85], texture: concrete, texture_scale: 4.0, roughness: 0.95}
    altar:       {base_colour: [140, 140, 136], secondary_colour: [80, 82, 78], texture: concrete, texture_scale: 1.0, roughness: 0.9}
    quay_stone:  {base_colour: [160, 150, 130], secondary_colour: [95, 90, 80], texture: brick, texture_scale: 1.2, roughness: 0.9}
    head_brick:  {base_colour: [120, 60, 48], secondary_colour: [160, 155, 145], texture: brick, texture_scale: 0.4, roughness: 0.9}
    caisson:     {base_colour: [60, 70, 90], secondary_colour: [120, 70, 40], texture: rust, texture_scale: 1.5, roughness: 0.6}
    hull_paint:  {base_colour: [30, 30, 34], secondary_colour: [120, 64, 34], texture: rust, texture_scale: 3.0, roughness: 0.55,
                  band_below_z: 5.0, band_colour: [120, 30, 30]}
    hatch_paint: {base_colour: [60, 110, 70], secondary_colour: [110, 70, 40], texture: rust, texture_scale: 1.5, roughness: 0.5}
    house_paint: {base_colour: [210, 205, 190], texture: paint, texture_scale: 1.5, roughness: 0.5}
    crane_paint: {base_colour: [200, 190, 60], secondary_colour: [110, 80, 40], texture: rust, texture_scale: 1.0, roughness: 0.5}
    keel_block:  {base_colour: [100, 80, 60], secondary_colour: [60, 45, 30], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    mobile_crane: {base_colour: [220, 90, 30], texture: metal, texture_scale: 1.0, roughness: 0.5}
    steel_stock: {base_colour: [110, 100, 95], secondary_colour: [130, 70, 40], texture: rust, texture_scale: 0.6, roughness: 0.7}
    timber:      {base_colour: [160, 120, 80], secondary_colour: [110, 80, 50], texture: paint, texture_scale: 0.5, roughness: 1.0}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -6.0, -1.0], max: [175.0, 42.0, 0.0]}
    # Stepped side walls: two altars and the quay wall above them.
    - {name: south_altar_low,  type: box, class: harbor_wall, material: altar, min: [-5.0, -2.0, -1.0], max: [175.0, 0.0, 3.0]}
    - {name: south_altar_high, type: box, class: harbor_wall, material: altar, min: [-5.0, -4.0, -1.0], max: [175.0, -2.0, 6.0]}
    - {name: south_quay, type: box, class: harbor_wall, material: quay_stone, min: [-5.0, -8.0, -1.0], max: [175.0, -4.0, 11.0]}
    - {name: north_altar_low,  type: box, class: harbor_wall, material: altar, min: [-5.0, 36.0, -1.0], max: [175.0, 38.0, 3.0]}
    - {name: north_altar_high, type: box, class: harbor_wall, material: altar, min: [-5.0, 38.0, -1.0], max: [175.0, 40.0, 6.0]}
    - {name: north_quay, type: box, class: harbor_wall, material: quay_stone, min: [-5.0, 40.0, -1.0], max: [175.0, 44.0, 11.0]}
    - {name: head_wall, type: box, class: harbor_wall, material: head_brick, min: [-4.0, -8.0, -1.0], max: [0.0, 44.0, 11.0]}
    - {name: caisson, type: box, class: harbor_wall, material: caisson, min: [170.0, -8.0, -1.0], max: [174.0, 44.0, 11.0]}

    # The vessel: 130 m from x = 22, five hatches, four deck cranes, superstructure aft.
    - {name: hull, type: hull, class: vessel, material: hull_paint, stern_keel: [22.0, 18.0, 1.4], yaw_deg: 1.0,
       length: 130.0, beam: 22.0, depth: 8.4, bow_fraction: 0.2, bilge_exponent: 7.0, sheer: 0.5}
    - {name: hatch, type: box, class: vessel, material: hatch_paint, min: [50.0, 12.0, 9.8], max: [63.0, 24.0, 11.2],
       repeat: {count: 5, offset: [17.0, 0.0, 0.0]}}
    - {name: deck_crane, type: cylinder, class: vessel, material: crane_paint, base: [66.5, 18.0, 9.8], radius: 0.9, height: 7.0,
       repeat: {count: 4, offset: [17.0, 0.0, 0.0]}}
    - {name: superstructure, type: box, class: vessel, material: house_paint, min: [25.0, 10.0, 9.8], max: [38.0, 26.0, 19.0]}
    - {name: wheelhouse, type: box, class: vessel, material: house_paint, min: [30.0, 8.5, 19.0], max: [37.0, 27.5, 21.5]}
    - {name: funnel, type: box, class: vessel, material: hull_paint, min: [26.0, 15.5, 19.0], max: [29.0, 20.5, 24.0]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [25.0, 16.6, 0.0], max: [26.6, 19.4, 1.4],
       repeat: {count: 15, offset: [8.5, 0.0, 0.0]}}
    - {name: side_block_s, type: box, class: unknown, material: keel_block, min: [40.0, 9.0, 0.0], max: [41.2, 10.5, 2.2],
       repeat: {count: 6, offset: [16.0, 0.0, 0.0]}}
    - {name: side_block_n, type: box, class: unknown, material: keel_block, min: [40.0, 25.5, 0.0], max: [41.2, 27.0, 2.2],
       repeat: {count: 6, offset: [16.0, 0.0, 0.0]}}

    # Mobile cranes and stock on the dock floor.
    - {name: mobile_crane_body, type: box, class: unknown, material: mobile_crane, movable: true, min: [10.0, 26.0, 0.0], max: [22.0, 29.0, 3.2]}
    - {name: mobile_crane_boom, type: box, class: unknown, material: mobile_crane, movable: true, min: [14.0, 27.0, 3.2], max: [15.0, 28.0, 18.0]}
    - {name: steel_plates, type: box, class: unknown, material: steel_stock, movable: true, min: [150.0, 2.0, 0.0], max: [160.0, 5.0, 1.2],
       repeat: {count: 3, offset: [0.0, 4.5, 0.0]}}
    - {name: timber_stack, type: box, class: unknown, material: timber, movable: true, min: [6.0, 4.0, 0.0], max: [10.0, 6.0, 1.5],
       repeat: {count: 2, offset: [0.0, 3.0, 0.0]}}
    - {name: drums, type: cylinder, class: unknown, material: steel_stock, movable: true, base: [150.0, 30.0, 0.0], radius: 0.3, height: 0.9,
       repeat: {count: 8, offset: [0.75, 0.0, 0.0]}}
