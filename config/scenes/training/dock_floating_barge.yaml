# A training scene (semex dataset --scene): a floating dock, 100 x 24 m, its two side walls
# steel pontoon tanks painted dark green with a white walkway rail on top and open at both
# ends (harbor water beyond, here the floor's far quays), holding a 64 m deck-cargo barge (a
# boxy hull with a raked bow, no superstructure, a deckhouse aft) and a 20 m pilot boat
# (orange house on a black hull); wing cranes on the walls, gangways, coils of mooring rope
# and a compressor on the floor; a hazy, white-sky noon. Randomised per image as the default
# scene. Not the test scene nor the validation dock.
scene:
  name: dock_floating_barge
  workspace: {min: [0.0, 0.0, 0.0], max: [100.0, 24.0, 8.0]}
  default_viewpoint: {position: [6.0, 2.5, 3.0], yaw_deg: 18.0}
  lighting:
    sun_azimuth_deg: 200.0
    sun_elevation_deg: 65.0
    sun_colour: [250, 248, 240]
    sun_intensity: 0.7
    ambient: [170, 172, 175]
    sky_zenith_colour: [175, 185, 200]
    sky_horizon_colour: [225, 228, 232]
    haze_density: 0.012
    haze_colour: [222, 226, 230]
    exposure: 1.0
    shadows: true

  materials:
    pontoon_deck: {base_colour: [95, 90, 85], secondary_colour: [130, 80, 45], texture: rust, texture_scale: 2.0, roughness: 0.8}
    tank_green:  {base_colour: [45, 85, 60], secondary_colour: [120, 75, 40], texture: rust, texture_scale: 1.2, roughness: 0.6}
    rail_white:  {base_colour: [230, 230, 225], texture: paint, texture_scale: 1.0, roughness: 0.5}
    quay_stone:  {base_colour: [150, 140, 125], secondary_colour: [100, 92, 82], texture: brick, texture_scale: 1.6, roughness: 0.9}
    barge_hull:  {base_colour: [70, 75, 80], secondary_colour: [140, 85, 45], texture: rust, texture_scale: 2.5, roughness: 0.6,
                  band_below_z: 2.5, band_colour: [150, 35, 30]}
    barge_deck:  {base_colour: [115, 100, 85], secondary_colour: [80, 70, 60], texture: metal, texture_scale: 2.0, roughness: 0.7}
    deckhouse:   {base_colour: [220, 220, 215], texture: paint, texture_scale: 1.0, roughness: 0.4}
    pilot_hull:  {base_colour: [25, 25, 28], texture: paint, texture_scale: 1.0, roughness: 0.4}
    pilot_house: {base_colour: [240, 120, 25], texture: paint, texture_scale: 0.8, roughness: 0.4}
    keel_block:  {base_colour: [120, 95, 72], secondary_colour: [75, 58, 42], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    crane_white: {base_colour: [215, 215, 210], secondary_colour: [120, 80, 50], texture: rust, texture_scale: 0.8, roughness: 0.5}
    rope_beige:  {base_colour: [200, 180, 130], texture: brick, texture_scale: 0.2, roughness: 1.0}
    compressor_blue: {base_colour: [40, 90, 160], texture: metal, texture_scale: 1.0, roughness: 0.6}

  objects:
    - {name: pontoon_floor, type: box, class: floor, material: pontoon_deck, min: [-30.0, -5.0, -1.0], max: [130.0, 29.0, 0.0]}
    - {name: south_tank, type: box, class: harbor_wall, material: tank_green, min: [0.0, -4.0, -1.0], max: [100.0, 0.0, 6.5]}
    - {name: south_rail, type: box, class: harbor_wall, material: rail_white, min: [0.0, -0.3, 6.5], max: [100.0, 0.0, 7.6]}
    - {name: north_tank, type: box, class: harbor_wall, material: tank_green, min: [0.0, 24.0, -1.0], max: [100.0, 28.0, 6.5]}
    - {name: north_rail, type: box, class: harbor_wall, material: rail_white, min: [0.0, 24.0, 6.5], max: [100.0, 24.3, 7.6]}
    # The open ends look out on the harbour's far quays.
    - {name: west_quay, type: box, class: harbor_wall, material: quay_stone, min: [-30.0, -30.0, -1.0], max: [-25.0, 55.0, 4.0]}
    - {name: east_quay, type: box, class: harbor_wall, material: quay_stone, min: [125.0, -30.0, -1.0], max: [130.0, 55.0, 4.0]}

    # The barge: 64 m from x = 10, boxy, with a deckhouse aft; the pilot boat ahead of it.
    - {name: barge_hull, type: hull, class: vessel, material: barge_hull, stern_keel: [10.0, 12.0, 1.0], yaw_deg: 0.0,
       length: 64.0, beam: 16.0, depth: 4.5, bow_fraction: 0.12, bilge_exponent: 8.0, sheer: 0.2}
    - {name: barge_deck_cargo, type: box, class: vessel, material: barge_deck, min: [22.0, 5.5, 5.5], max: [66.0, 18.5, 6.2]}
    - {name: barge_deckhouse, type: box, class: vessel, material: deckhouse, min: [11.5, 8.0, 5.5], max: [18.0, 16.0, 9.5]}
    - {name: pilot_hull, type: hull, class: vessel, material: pilot_hull, stern_keel: [78.0, 12.0, 0.8], yaw_deg: 3.0,
       length: 20.0, beam: 6.0, depth: 2.6, bow_fraction: 0.4, bilge_exponent: 2.5, sheer: 0.6}
    - {name: pilot_house, type: box, class: vessel, material: pilot_house, min: [86.0, 10.0, 3.4], max: [92.0, 14.0, 6.0]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [13.0, 11.0, 0.0], max: [14.4, 13.0, 1.0],
       repeat: {count: 9, offset: [7.0, 0.0, 0.0]}}

    # Wing cranes on the tank tops, rope coils and a compressor on the floor.
    - {name: wing_crane_south, type: box, class: unknown, material: crane_white, min: [40.0, -3.0, 6.5], max: [41.5, -1.5, 18.0]}
    - {name: wing_crane_north, type: box, class: unknown, material: crane_white, min: [60.0, 25.5, 6.5], max: [61.5, 27.0, 18.0]}
    - {name: rope_coils, type: cylinder, class: unknown, material: rope_beige, movable: true, base: [30.0, 21.5, 0.0], radius: 0.8, height: 0.6,
       repeat: {count: 4, offset: [2.5, 0.0, 0.0]}}
    - {name: compressor, type: box, class: unknown, material: compressor_blue, movable: true, min: [70.0, 1.5, 0.0], max: [73.5, 3.2, 1.8]}
