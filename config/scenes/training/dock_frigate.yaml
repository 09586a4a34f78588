# A training scene (semex dataset --scene): a naval dry dock of 100 x 22 m with plain grey
# concrete walls, holding a 82 m frigate painted the same grey: a raked hull, a long
# superstructure with a mast, a gun mount and a helicopter hangar; lighting towers,
# bollards and a site cabin on the quay floor; low evening sun. Wall and vessel share a
# colour here so that the network must tell them apart by shape. Randomised per image as the
# default scene. Not the test scene nor the validation dock.
scene:
  name: dock_frigate
  workspace: {min: [0.0, 0.0, 0.0], max: [100.0, 22.0, 8.0]}
  default_viewpoint: {position: [10.0, 2.5, 3.0], yaw_deg: 15.0}
  lighting:
    sun_azimuth_deg: 290.0
    sun_elevation_deg: 18.0
    sun_colour: [255, 215, 170]
    sun_intensity: 0.8
    ambient: [140, 140, 155]
    sky_zenith_colour: [110, 120, 170]
    sky_horizon_colour: [230, 190, 160]
    haze_density: 0.01
    haze_colour: [220, 195, 175]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:  {base_colour: [115, 115, 112], secondary_colour: [70, 70, 68], texture: concrete, texture_scale: 4.0, roughness: 0.9}
    wall_grey:   {base_colour: [135, 138, 140], secondary_colour: [95, 98, 100], texture: concrete, texture_scale: 2.5, roughness: 0.9}
    gate_steel:  {base_colour: [80, 85, 90], secondary_colour: [130, 75, 40], texture: rust, texture_scale: 1.2, roughness: 0.6}
    navy_grey:   {base_colour: [128, 134, 138], secondary_colour: [90, 92, 94], texture: paint, texture_scale: 2.0, roughness: 0.5,
                  band_below_z: 2.6, band_colour: [60, 30, 30]}
    deck_dark:   {base_colour: [70, 74, 76], texture: metal, texture_scale: 1.0, roughness: 0.6}
    mast_grey:   {base_colour: [150, 155, 158], texture: metal, texture_scale: 0.6, roughness: 0.5}
    keel_block:  {base_colour: [110, 90, 70], secondary_colour: [70, 55, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    tower_yellow: {base_colour: [220, 190, 40], secondary_colour: [80, 80, 80], texture: metal, texture_scale: 0.8, roughness: 0.5}
    bollard_black: {base_colour: [30, 30, 32], texture: paint, texture_scale: 0.5, roughness: 0.6}
    cabin_blue:  {base_colour: [50, 90, 150], texture: metal, texture_scale: 1.0, roughness: 0.6}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [105.0, 27.0, 0.0]}
    - {name: south_wall, type: box, class: harbor_wall, material: wall_grey, min: [-5.0, -4.0, -1.0], max: [105.0, 0.0, 9.0]}
    - {name: north_wall, type: box, class: harbor_wall, material: wall_grey, min: [-5.0, 22.0, -1.0], max: [105.0, 26.0, 9.0]}
    - {name: head_wall,  type: box, class: harbor_wall, material: wall_grey, min: [-4.0, 0.0, -1.0], max: [0.0, 22.0, 9.0]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: gate_steel, min: [100.0, 0.0, -1.0], max: [103.0, 22.0, 9.0]}

    # The vessel: 82 m from x = 9, hangar aft, superstructure midships, gun forward.
    - {name: hull, type: hull, class: vessel, material: navy_grey, stern_keel: [9.0, 11.0, 1.3], yaw_deg: 0.5,
       length: 82.0, beam: 12.5, depth: 7.0, bow_fraction: 0.4, bilge_exponent: 3.0, sheer: 0.9}
    - {name: flight_deck, type: box, class: vessel, material: deck_dark, min: [9.5, 6.5, 8.3], max: [22.0, 15.5, 8.5]}
    - {name: hangar, type: box, class: vessel, material: navy_grey, min: [22.0, 6.5, 8.3], max: [34.0, 15.5, 13.0]}
    - {name: superstructure, type: box, class: vessel, material: navy_grey, min: [34.0, 7.0, 8.3], max: [58.0, 15.0, 14.5]}
    - {name: bridge, type: box, class: vessel, material: navy_grey, min: [52.0, 7.5, 14.5], max: [58.0, 14.5, 17.0]}
    - {name: mast, type: cylinder, class: vessel, material: mast_grey, base: [48.0, 11.0, 14.5], radius: 0.8, height: 10.0, segments: 8}
    - {name: gun_mount, type: cylinder, class: vessel, material: navy_grey, base: [68.0, 11.0, 8.3], radius: 1.8, height: 1.8, segments: 16}
    - {name: gun_barrel, type: box, class: vessel, material: mast_grey, min: [69.5, 10.8, 9.2], max: [75.0, 11.2, 9.6]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [12.0, 10.0, 0.0], max: [13.2, 12.0, 1.3],
       repeat: {count: 10, offset: [7.0, 0.0, 0.0]}}

    # Lighting towers and bollards along the walls, a site cabin by the head wall.
    - {name: light_tower, type: cylinder, class: unknown, material: tower_yellow, base: [20.0, 1.2, 0.0], radius: 0.25, height: 11.0, segments: 8,
       repeat: {count: 4, offset: [22.0, 0.0, 0.0]}}
    - {name: light_tower_n, type: cylinder, class: unknown, material: tower_yellow, base: [30.0, 20.8, 0.0], radius: 0.25, height: 11.0, segments: 8,
       repeat: {count: 3, offset: [22.0, 0.0, 0.0]}}
    - {name: bollard, type: cylinder, class: unknown, material: bollard_black, base: [6.0, 0.8, 0.0], radius: 0.35, height: 0.8, segments: 12,
       repeat: {count: 8, offset: [12.0, 0.0, 0.0]}}
    - {name: site_cabin, type: box, class: unknown, material: cabin_blue, movable: true, min: [2.0, 15.0, 0.0], max: [4.44, 21.06, 2.59]}
