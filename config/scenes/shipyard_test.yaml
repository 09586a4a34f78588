# The segmentation test scene (semex dataset --split test, semex eval-seg --split test): a
# second dry dock that training never sees, as the paper's Gazebo test set. Against
# shipyard.yaml it has another vessel (shorter, beamier, fuller bilge, superstructure
# forward, grey hull with a green boot-topping), other wall and floor textures, another
# crane and container layout, and evening light from the west with more haze.
# `semex dataset --split test` and `semex eval-seg --split test` load it in place of the
# configured scene (their --scene option names another file).
scene:
  name: shipyard_test
  workspace: {min: [0.0, 0.0, 0.0], max: [120.0, 28.0, 8.0]}
  default_viewpoint: {position: [12.0, 3.0, 3.0], yaw_deg: 25.0}
  lighting:
    sun_azimuth_deg: 255.0
    sun_elevation_deg: 28.0
    sun_colour: [255, 222, 190]
    sun_intensity: 0.9
    ambient: [140, 140, 150]
    sky_zenith_colour: [88, 120, 170]
    sky_horizon_colour: [215, 205, 195]
    haze_density: 0.008
    haze_colour: [210, 200, 192]
    exposure: 1.1
    shadows: true

  materials:
    dock_floor:   {base_colour: [96, 98, 104], secondary_colour: [140, 136, 120], texture: concrete, texture_scale: 1.5, roughness: 0.8}
    quay_wall:    {base_colour: [120, 112, 100], secondary_colour: [70, 72, 64], texture: brick, texture_scale: 0.8, roughness: 0.9}
    stone_wall:   {base_colour: [180, 176, 168], secondary_colour: [110, 104, 96], texture: concrete, texture_scale: 4.0, roughness: 0.9}
    dock_gate:    {base_colour: [40, 60, 45], secondary_colour: [120, 70, 40], texture: rust, texture_scale: 2.5, roughness: 0.6}
    hull_paint:   {base_colour: [150, 154, 156], secondary_colour: [110, 70, 40], texture: rust, texture_scale: 1.6, roughness: 0.5,
                   band_below_z: 3.6, band_colour: [40, 96, 58]}
    cream_paint:  {base_colour: [226, 214, 180], texture: paint, texture_scale: 1.5, roughness: 0.5}
    keel_block:   {base_colour: [90, 90, 95], secondary_colour: [60, 58, 56], texture: concrete, texture_scale: 0.5, roughness: 1.0}
    crane_red:    {base_colour: [180, 40, 30], secondary_colour: [90, 60, 40], texture: rust, texture_scale: 1.2, roughness: 0.45}
    container_grey:  {base_colour: [150, 150, 150], texture: metal, texture_scale: 1.0, roughness: 0.6}
    container_red:   {base_colour: [150, 30, 30], texture: metal, texture_scale: 1.0, roughness: 0.6}
    container_white: {base_colour: [220, 220, 215], texture: metal, texture_scale: 1.0, roughness: 0.6}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [125.0, 33.0, 0.0]}
    - {name: south_wall, type: box, class: harbor_wall, material: quay_wall, min: [-5.0, -4.0, -1.0], max: [125.0, 0.0, 9.0]}
    - {name: north_wall, type: box, class: harbor_wall, material: stone_wall, min: [-5.0, 28.0, -1.0], max: [125.0, 32.0, 9.0]}
    - {name: head_wall,  type: box, class: harbor_wall, material: stone_wall, min: [-4.0, 0.0, -1.0], max: [0.0, 28.0, 9.0]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: dock_gate, min: [120.0, 0.0, -1.0], max: [123.0, 28.0, 9.0]}

    # The vessel: 80 m, beamy, slightly off the dock axis, its superstructure forward.
    - {name: hull, type: hull, class: vessel, material: hull_paint, stern_keel: [18.0, 13.5, 1.0], yaw_deg: 2.0,
       length: 80.0, beam: 15.0, depth: 6.0, bow_fraction: 0.25, bilge_exponent: 3.5, sheer: 0.4}
    - {name: bridge,  type: box, class: vessel, material: cream_paint, min: [70.0, 9.5, 7.2], max: [78.0, 19.0, 12.0]}
    - {name: bridge_top, type: box, class: vessel, material: cream_paint, min: [72.0, 11.0, 12.0], max: [76.0, 17.5, 13.8]}
    - {name: crane_post, type: cylinder, class: vessel, material: cream_paint, base: [40.0, 14.0, 7.0], radius: 0.7, height: 6.0}
    - {name: hatch, type: box, class: vessel, material: hull_paint, min: [30.0, 10.0, 7.0], max: [60.0, 18.0, 8.0]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [20.0, 12.3, 0.0], max: [21.5, 15.0, 1.0],
       repeat: {count: 10, offset: [7.5, 0.0, 0.0]}}

    # A single-girder crane near the dock head and a few containers and drums.
    - {name: crane_leg_south, type: box, class: unknown, material: crane_red, min: [8.0, 0.8, 0.0], max: [9.0, 1.8, 12.0]}
    - {name: crane_leg_north, type: box, class: unknown, material: crane_red, min: [8.0, 26.2, 0.0], max: [9.0, 27.2, 12.0]}
    - {name: crane_girder, type: box, class: unknown, material: crane_red, min: [7.8, 0.5, 12.0], max: [9.2, 27.5, 13.2]}
    - {name: containers_a, type: box, class: unknown, material: container_grey, min: [100.0, 1.0, 0.0], max: [106.06, 3.44, 2.59],
       repeat: {count: 2, offset: [7.0, 0.0, 0.0]}}
    - {name: container_b, type: box, class: unknown, material: container_red, min: [100.0, 1.0, 2.59], max: [106.06, 3.44, 5.18]}
    - {name: container_c, type: box, class: unknown, material: container_white, centre: [50.0, 25.5, 1.295], size: [6.06, 2.44, 2.59], yaw_deg: -5.0}
    - {name: drums, type: cylinder, class: unknown, material: container_red, base: [3.0, 24.0, 0.0], radius: 0.3, height: 0.9,
       repeat: {count: 5, offset: [0.8, 0.0, 0.0]}}
