# The default scene: a dry dock of 145 x 30 x 8 m holding a vessel on keel blocks, harbor
# walls on every side, a gantry crane past the bow and stacks of containers at the dock head.
# World frame: x along the dock, y across, z up; the dock floor is z = 0.
scene:
  name: shipyard
  workspace: {min: [0.0, 0.0, 0.0], max: [145.0, 30.0, 8.0]}
  # Shows the vessel's stern quarter, the dock floor and the south harbor wall.
  default_viewpoint: {position: [13.0, 3.0, 3.0], yaw_deg: 30.0}
  lighting:
    sun_azimuth_deg: 140.0
    sun_elevation_deg: 48.0
    sun_colour: [255, 245, 225]
    sun_intensity: 1.0
    ambient: [150, 158, 170]
    sky_zenith_colour: [70, 115, 190]
    sky_horizon_colour: [190, 208, 228]
    haze_density: 0.002
    haze_colour: [200, 208, 218]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:   {base_colour: [150, 146, 138], secondary_colour: [70, 66, 60], texture: concrete, texture_scale: 3.0, roughness: 0.95}
    quay_wall:    {base_colour: [165, 160, 150], secondary_colour: [90, 95, 85], texture: concrete, texture_scale: 2.0, roughness: 0.9}
    brick_wall:   {base_colour: [140, 70, 52], secondary_colour: [175, 170, 160], texture: brick, texture_scale: 0.5, roughness: 0.9}
    dock_gate:    {base_colour: [70, 78, 84], secondary_colour: [110, 60, 35], texture: rust, texture_scale: 1.5, roughness: 0.6}
    hull_paint:   {base_colour: [32, 44, 66], secondary_colour: [122, 62, 30], texture: rust, texture_scale: 2.5, roughness: 0.55,
                   band_below_z: 4.2, band_colour: [150, 34, 28]}
    white_paint:  {base_colour: [228, 228, 222], texture: paint, texture_scale: 2.0, roughness: 0.5}
    funnel_paint: {base_colour: [150, 40, 35], texture: paint, texture_scale: 1.0, roughness: 0.5}
    keel_block:   {base_colour: [120, 88, 58], secondary_colour: [70, 50, 35], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    crane_yellow: {base_colour: [232, 182, 24], secondary_colour: [120, 80, 30], texture: rust, texture_scale: 1.0, roughness: 0.45}
    container_blue:   {base_colour: [36, 78, 150], texture: metal, texture_scale: 1.2, roughness: 0.6}
    container_orange: {base_colour: [210, 100, 30], texture: metal, texture_scale: 1.2, roughness: 0.6}
    container_green:  {base_colour: [40, 120, 70], texture: metal, texture_scale: 1.2, roughness: 0.6}

  objects:
    # Dock floor and walls: the floor's top face is z = 0, the walls rise to the quay at 10 m.
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [150.0, 35.0, 0.0]}
    - {name: south_wall, type: box, class: harbor_wall, material: quay_wall, min: [-5.0, -4.0, -1.0], max: [150.0, 0.0, 10.0]}
    - {name: north_wall, type: box, class: harbor_wall, material: quay_wall, min: [-5.0, 30.0, -1.0], max: [150.0, 34.0, 10.0]}
    - {name: head_wall,  type: box, class: harbor_wall, material: brick_wall, min: [-4.0, 0.0, -1.0], max: [0.0, 30.0, 10.0]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: dock_gate, min: [145.0, 0.0, -1.0], max: [148.0, 30.0, 10.0]}

    # The vessel: a 100 m hull on keel blocks, its superstructure aft and a mast forward.
    - {name: hull, type: hull, class: vessel, material: hull_paint, stern_keel: [22.0, 15.0, 1.2],
       length: 100.0, beam: 16.0, depth: 6.5, bow_fraction: 0.35, bilge_exponent: 6.0, sheer: 0.8}
    - {name: deckhouse,  type: box, class: vessel, material: white_paint, min: [23.0, 9.0, 7.7], max: [35.0, 21.0, 14.0]}
    - {name: wheelhouse, type: box, class: vessel, material: white_paint, min: [27.0, 8.0, 14.0], max: [33.0, 22.0, 16.5]}
    - {name: funnel, type: cylinder, class: vessel, material: funnel_paint, base: [25.5, 15.0, 14.0], radius: 1.6, height: 5.0}
    - {name: mast, type: cylinder, class: vessel, material: white_paint, base: [110.0, 15.0, 8.0], radius: 0.3, height: 7.0, segments: 12}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [24.0, 13.8, 0.0], max: [25.2, 16.2, 1.2],
       repeat: {count: 11, offset: [8.0, 0.0, 0.0]}}

    # Gantry crane spanning the dock past the bow.
    - {name: crane_leg_south, type: box, class: unknown, material: crane_yellow, min: [128.0, 1.0, 0.0], max: [129.2, 2.2, 13.0],
       repeat: {count: 2, offset: [7.0, 0.0, 0.0]}}
    - {name: crane_leg_north, type: box, class: unknown, material: crane_yellow, min: [128.0, 27.8, 0.0], max: [129.2, 29.0, 13.0],
       repeat: {count: 2, offset: [7.0, 0.0, 0.0]}}
    - {name: crane_girder, type: box, class: unknown, material: crane_yellow, min: [127.8, 0.6, 13.0], max: [129.4, 29.4, 14.4],
       repeat: {count: 2, offset: [7.0, 0.0, 0.0]}}
    - {name: crane_trolley, type: box, class: unknown, material: crane_yellow, min: [128.5, 13.0, 14.4], max: [135.5, 17.0, 15.6]}
    - {name: crane_hook_cable, type: cylinder, class: unknown, material: crane_yellow, base: [132.0, 15.0, 6.5], radius: 0.08, height: 7.9, segments: 8}
    - {name: crane_hook, type: box, class: unknown, material: crane_yellow, min: [131.5, 14.5, 5.8], max: [132.5, 15.5, 6.5]}

    # Containers (6.06 x 2.44 x 2.59 m) at the dock head and along the south gangway.
    - {name: containers_a, type: box, class: unknown, material: container_blue, movable: true, min: [2.0, 2.0, 0.0], max: [8.06, 4.44, 2.59],
       repeat: {count: 3, offset: [0.0, 2.6, 0.0]}}
    - {name: containers_a_top, type: box, class: unknown, material: container_orange, movable: true, min: [2.0, 2.0, 2.59], max: [8.06, 4.44, 5.18],
       repeat: {count: 2, offset: [0.0, 2.6, 0.0]}}
    - {name: containers_b, type: box, class: unknown, material: container_green, movable: true, min: [10.0, 21.0, 0.0], max: [16.06, 23.44, 2.59],
       repeat: {count: 3, offset: [0.0, 2.6, 0.0]}}
    - {name: container_c, type: box, class: unknown, material: container_orange, movable: true, min: [60.0, 0.8, 0.0], max: [66.06, 3.24, 2.59]}
    - {name: container_d, type: box, class: unknown, material: container_blue, movable: true, centre: [88.0, 27.5, 1.295], size: [6.06, 2.44, 2.59], yaw_deg: 8.0}
