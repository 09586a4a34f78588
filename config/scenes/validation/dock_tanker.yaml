# A validation scene (semex dataset --split val --scene): a dry dock that no training run
# renders, so that runs trained on different docks are compared on how they do in a dock
# they have not seen, as the test split asks, without choosing anything on the test scene.
# 150 x 30 m with walls of steel sheet piling and a concrete head; a 105 m product tanker,
# dark blue over a red boot-topping, its superstructure aft and a pipe rack along the deck; a
# gantry crane across the dock, site offices and a cherry picker; low morning light from the
# east. Randomised per image as the other docks. Neither a training dock nor the test dock.
scene:
  name: dock_tanker
  workspace: {min: [0.0, 0.0, 0.0], max: [150.0, 30.0, 8.0]}
  default_viewpoint: {position: [12.0, 3.5, 3.0], yaw_deg: 15.0}
  lighting:
    sun_azimuth_deg: 95.0
    sun_elevation_deg: 30.0
    sun_colour: [255, 240, 215]
    sun_intensity: 0.85
    ambient: [150, 155, 170]
    sky_zenith_colour: [95, 135, 190]
    sky_horizon_colour: [215, 215, 220]
    haze_density: 0.008
    haze_colour: [215, 215, 220]
    exposure: 1.0
    shadows: true

  materials:
    dock_floor:  {base_colour: [130, 128, 122], secondary_colour: [85, 80, 75], texture: concrete, texture_scale: 3.0, roughness: 0.95}
    sheet_pile:  {base_colour: [95, 85, 75], secondary_colour: [140, 80, 45], texture: rust, texture_scale: 0.8, roughness: 0.7}
    quay_cap:    {base_colour: [185, 182, 175], secondary_colour: [120, 118, 112], texture: concrete, texture_scale: 1.5, roughness: 0.9}
    head_wall:   {base_colour: [160, 158, 150], secondary_colour: [100, 98, 92], texture: concrete, texture_scale: 6.0, roughness: 0.9}
    dock_gate:   {base_colour: [70, 80, 70], secondary_colour: [120, 70, 40], texture: rust, texture_scale: 2.5, roughness: 0.6}
    hull_paint:  {base_colour: [35, 50, 95], secondary_colour: [110, 60, 35], texture: rust, texture_scale: 2.5, roughness: 0.5,
                  band_below_z: 4.2, band_colour: [150, 40, 35]}
    deck_paint:  {base_colour: [150, 60, 50], secondary_colour: [100, 60, 40], texture: metal, texture_scale: 1.5, roughness: 0.6}
    house_paint: {base_colour: [228, 228, 222], texture: paint, texture_scale: 1.5, roughness: 0.5}
    pipe_paint:  {base_colour: [200, 200, 195], secondary_colour: [120, 90, 60], texture: metal, texture_scale: 0.6, roughness: 0.5}
    keel_block:  {base_colour: [120, 95, 70], secondary_colour: [70, 55, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    gantry_blue: {base_colour: [40, 90, 160], secondary_colour: [110, 80, 50], texture: rust, texture_scale: 1.0, roughness: 0.5}
    office_white: {base_colour: [215, 218, 220], texture: metal, texture_scale: 1.0, roughness: 0.6}
    picker_green: {base_colour: [60, 150, 60], texture: paint, texture_scale: 1.0, roughness: 0.5}
    hose_black:  {base_colour: [35, 35, 38], texture: paint, texture_scale: 0.5, roughness: 0.8}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [155.0, 35.0, 0.0]}
    - {name: south_pile, type: box, class: harbor_wall, material: sheet_pile, min: [-5.0, -4.0, -1.0], max: [155.0, 0.0, 7.5]}
    - {name: south_cap,  type: box, class: harbor_wall, material: quay_cap, min: [-5.0, -4.0, 7.5], max: [155.0, 0.0, 9.0]}
    - {name: north_pile, type: box, class: harbor_wall, material: sheet_pile, min: [-5.0, 30.0, -1.0], max: [155.0, 34.0, 7.5]}
    - {name: north_cap,  type: box, class: harbor_wall, material: quay_cap, min: [-5.0, 30.0, 7.5], max: [155.0, 34.0, 9.0]}
    - {name: head_wall,  type: box, class: harbor_wall, material: head_wall, min: [-4.0, 0.0, -1.0], max: [0.0, 30.0, 9.0]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: dock_gate, min: [150.0, 0.0, -1.0], max: [153.0, 30.0, 9.0]}

    # The vessel: 105 m from x = 25, superstructure aft, pipe rack and manifold crane midships.
    # The deck trunk and the forecastle are straight boxes: where the bow narrows they stand
    # out over its sides (up to 2 m and 4 m), an exaggerated flare. Left as it is: the
    # validation set was rendered and the runs chosen with this scene.
    - {name: hull, type: hull, class: vessel, material: hull_paint, stern_keel: [25.0, 15.0, 1.2], yaw_deg: -1.0,
       length: 105.0, beam: 18.0, depth: 7.8, bow_fraction: 0.25, bilge_exponent: 6.0, sheer: 0.4}
    - {name: superstructure, type: box, class: vessel, material: house_paint, min: [27.0, 8.0, 9.0], max: [38.0, 22.0, 17.0]}
    - {name: wheelhouse, type: box, class: vessel, material: house_paint, min: [31.0, 6.5, 17.0], max: [37.0, 23.5, 19.5]}
    - {name: funnel, type: box, class: vessel, material: deck_paint, min: [27.5, 13.0, 17.0], max: [30.5, 17.0, 22.0]}
    - {name: pipe_rack, type: box, class: vessel, material: pipe_paint, min: [40.0, 14.2, 9.0], max: [120.0, 15.8, 10.6]}
    - {name: deck_trunk, type: box, class: vessel, material: deck_paint, min: [40.0, 9.0, 9.0], max: [120.0, 21.0, 9.4]}
    - {name: manifold_crane, type: cylinder, class: vessel, material: pipe_paint, base: [78.0, 20.0, 9.0], radius: 0.5, height: 5.5}
    - {name: forecastle, type: box, class: vessel, material: deck_paint, min: [118.0, 10.0, 9.0], max: [126.0, 20.0, 10.8]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [28.0, 13.8, 0.0], max: [29.4, 16.2, 1.2],
       repeat: {count: 12, offset: [8.0, 0.0, 0.0]}}

    # A gantry crane across the dock, site offices, a cherry picker and hoses on the floor.
    - {name: gantry_leg_s, type: box, class: unknown, material: gantry_blue, min: [90.0, 0.6, 0.0], max: [91.2, 1.8, 14.0]}
    - {name: gantry_leg_n, type: box, class: unknown, material: gantry_blue, min: [90.0, 28.2, 0.0], max: [91.2, 29.4, 14.0]}
    - {name: gantry_girder, type: box, class: unknown, material: gantry_blue, min: [89.8, 0.4, 14.0], max: [91.4, 29.6, 15.4]}
    - {name: site_office, type: box, class: unknown, material: office_white, movable: true, min: [4.0, 24.0, 0.0], max: [10.06, 26.44, 2.59],
       repeat: {count: 2, offset: [7.0, 0.0, 0.0]}}
    - {name: cherry_picker, type: box, class: unknown, material: picker_green, movable: true, min: [60.0, 3.0, 0.0], max: [64.0, 5.0, 2.0]}
    - {name: picker_boom, type: box, class: unknown, material: picker_green, movable: true, min: [61.5, 3.6, 2.0], max: [62.3, 4.4, 7.5]}
    - {name: hose, type: box, class: unknown, material: hose_black, movable: true, min: [135.0, 4.0, 0.0], max: [145.0, 4.4, 0.4],
       repeat: {count: 3, offset: [0.0, 6.0, 0.0]}}
