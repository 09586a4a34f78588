# A training scene (semex dataset --scene): a second dry dock, so that the network learns the
# classes from more than one layout. 125 x 26 m, 8.5 m walls of brick, concrete and stone; an
# offshore supply vessel of 70 m with its bridge forward and a long open aft deck; a tower
# crane and scaffolding beside it; overcast light. Randomised per image as the default scene.
# Not the test scene (scenes/shipyard_test.yaml), which training never renders.
scene:
  name: dock_supply_vessel
  workspace: {min: [0.0, 0.0, 0.0], max: [125.0, 26.0, 8.0]}
  default_viewpoint: {position: [15.0, 3.0, 3.0], yaw_deg: 20.0}
  lighting:
    sun_azimuth_deg: 60.0
    sun_elevation_deg: 62.0
    sun_colour: [240, 240, 240]
    sun_intensity: 0.55
    ambient: [175, 175, 180]
    sky_zenith_colour: [150, 155, 165]
    sky_horizon_colour: [200, 202, 205]
    haze_density: 0.006
    haze_colour: [200, 202, 205]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:  {base_colour: [110, 108, 104], secondary_colour: [60, 58, 55], texture: concrete, texture_scale: 2.0, roughness: 0.9}
    south_wall:  {base_colour: [150, 84, 64], secondary_colour: [190, 185, 175], texture: brick, texture_scale: 0.6, roughness: 0.9}
    north_wall:  {base_colour: [172, 168, 160], secondary_colour: [120, 116, 110], texture: concrete, texture_scale: 5.0, roughness: 0.9}
    stone_head:  {base_colour: [196, 186, 160], secondary_colour: [130, 122, 104], texture: brick, texture_scale: 1.6, roughness: 0.9}
    dock_gate:   {base_colour: [90, 92, 96], secondary_colour: [120, 70, 40], texture: rust, texture_scale: 2.0, roughness: 0.6}
    hull_paint:  {base_colour: [190, 60, 40], secondary_colour: [110, 60, 35], texture: rust, texture_scale: 2.0, roughness: 0.5,
                  band_below_z: 3.2, band_colour: [40, 40, 44]}
    bridge_paint: {base_colour: [235, 235, 230], texture: paint, texture_scale: 1.5, roughness: 0.5}
    deck_grey:   {base_colour: [120, 125, 120], secondary_colour: [90, 70, 50], texture: metal, texture_scale: 1.5, roughness: 0.6}
    keel_block:  {base_colour: [140, 110, 80], secondary_colour: [80, 60, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    crane_white: {base_colour: [225, 225, 215], secondary_colour: [120, 90, 60], texture: rust, texture_scale: 1.0, roughness: 0.5}
    scaffold:    {base_colour: [170, 172, 176], texture: metal, texture_scale: 0.5, roughness: 0.4}
    container_yellow: {base_colour: [220, 180, 40], texture: metal, texture_scale: 1.2, roughness: 0.6}
    container_grey:   {base_colour: [130, 132, 136], texture: metal, texture_scale: 1.2, roughness: 0.6}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [130.0, 31.0, 0.0]}
    - {name: south_wall, type: box, class: harbor_wall, material: south_wall, min: [-5.0, -4.0, -1.0], max: [130.0, 0.0, 8.5]}
    - {name: north_wall, type: box, class: harbor_wall, material: north_wall, min: [-5.0, 26.0, -1.0], max: [130.0, 30.0, 8.5]}
    - {name: head_wall,  type: box, class: harbor_wall, material: stone_head, min: [-4.0, 0.0, -1.0], max: [0.0, 26.0, 8.5]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: dock_gate, min: [125.0, 0.0, -1.0], max: [128.0, 26.0, 8.5]}

    # The vessel: 70 m from x = 30, bridge and accommodation forward, open aft deck.
    - {name: hull, type: hull, class: vessel, material: hull_paint, stern_keel: [30.0, 13.0, 1.1], yaw_deg: -1.5,
       length: 70.0, beam: 16.0, depth: 6.4, bow_fraction: 0.3, bilge_exponent: 4.0, sheer: 0.6}
    - {name: accommodation, type: box, class: vessel, material: bridge_paint, min: [74.0, 7.5, 7.5], max: [88.0, 18.5, 11.0]}
    - {name: bridge, type: box, class: vessel, material: bridge_paint, min: [78.0, 6.5, 11.0], max: [86.0, 19.5, 13.6]}
    - {name: radar_mast, type: cylinder, class: vessel, material: bridge_paint, base: [82.0, 13.0, 13.6], radius: 0.35, height: 5.0, segments: 12}
    - {name: aft_rail, type: box, class: vessel, material: deck_grey, min: [31.0, 6.0, 7.5], max: [72.0, 6.4, 8.6]}
    - {name: aft_rail_n, type: box, class: vessel, material: deck_grey, min: [31.0, 19.6, 7.5], max: [72.0, 20.0, 8.6]}
    - {name: deck_crane, type: cylinder, class: vessel, material: deck_grey, base: [40.0, 17.0, 7.5], radius: 0.6, height: 4.5}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [32.0, 11.8, 0.0], max: [33.4, 14.2, 1.1],
       repeat: {count: 9, offset: [7.0, 0.0, 0.0]}}

    # A tower crane on the north quay, scaffolding towers beside the hull, a few containers.
    - {name: tower_mast, type: box, class: unknown, material: crane_white, min: [58.0, 27.0, 0.0], max: [59.6, 28.6, 22.0]}
    - {name: tower_boom, type: box, class: unknown, material: crane_white, min: [40.0, 27.3, 22.0], max: [80.0, 28.3, 23.2]}
    - {name: scaffold_tower, type: box, class: unknown, material: scaffold, movable: true, min: [45.0, 3.2, 0.0], max: [47.0, 4.4, 7.0],
       repeat: {count: 3, offset: [12.0, 0.0, 0.0]}}
    - {name: containers, type: box, class: unknown, material: container_yellow, movable: true, min: [108.0, 20.0, 0.0], max: [114.06, 22.44, 2.59],
       repeat: {count: 2, offset: [0.0, -2.6, 0.0]}}
    - {name: container_top, type: box, class: unknown, material: container_grey, movable: true, min: [108.0, 20.0, 2.59], max: [114.06, 22.44, 5.18]}
    - {name: gas_bottles, type: cylinder, class: unknown, material: container_grey, movable: true, base: [10.0, 3.0, 0.0], radius: 0.25, height: 1.4,
       repeat: {count: 6, offset: [0.7, 0.0, 0.0]}}
