# A training scene (semex dataset --scene): a 110 x 26 m dock walled with rusty steel sheet
# piling over a concrete toe, holding an 82 m hopper dredger: a red-brown hull over a black
# boot-topping, the bridge and accommodation forward, a long open hopper amidships, gantries
# and a drag arm along the starboard side; floating-pipeline pontoons, yellow dredge-pipe
# sections, a welding trailer and gas racks on the floor; a grey, hazy overcast with a green
# cast. Randomised per image as the default scene. Not the test scene nor the validation
# dock.
scene:
  name: dock_dredger
  workspace: {min: [0.0, 0.0, 0.0], max: [110.0, 26.0, 8.0]}
  default_viewpoint: {position: [9.0, 2.5, 3.0], yaw_deg: 18.0}
  lighting:
    sun_azimuth_deg: 250.0
    sun_elevation_deg: 45.0
    sun_colour: [225, 235, 225]
    sun_intensity: 0.45
    ambient: [175, 185, 175]
    sky_zenith_colour: [150, 160, 155]
    sky_horizon_colour: [200, 208, 200]
    haze_density: 0.014
    haze_colour: [195, 205, 195]
    exposure: 1.0
    shadows: false

  materials:
    dock_floor:  {base_colour: [120, 118, 105], secondary_colour: [80, 78, 68], texture: concrete, texture_scale: 1.5, roughness: 0.95}
    sheet_pile:  {base_colour: [120, 70, 40], secondary_colour: [70, 60, 55], texture: rust, texture_scale: 0.7, roughness: 0.7}
    toe:         {base_colour: [150, 148, 140], secondary_colour: [100, 98, 92], texture: concrete, texture_scale: 2.0, roughness: 0.9}
    gate_steel:  {base_colour: [70, 80, 75], secondary_colour: [120, 75, 40], texture: rust, texture_scale: 1.5, roughness: 0.6}
    hull_brown:  {base_colour: [130, 50, 35], secondary_colour: [80, 60, 45], texture: rust, texture_scale: 2.0, roughness: 0.5,
                  band_below_z: 3.2, band_colour: [28, 28, 30]}
    house_cream: {base_colour: [225, 215, 185], texture: paint, texture_scale: 1.0, roughness: 0.4}
    hopper_grey: {base_colour: [85, 85, 80], secondary_colour: [120, 80, 50], texture: metal, texture_scale: 2.0, roughness: 0.6}
    gantry_yellow: {base_colour: [215, 175, 35], secondary_colour: [110, 80, 40], texture: rust, texture_scale: 0.6, roughness: 0.5}
    pipe_black:  {base_colour: [40, 40, 42], secondary_colour: [90, 60, 40], texture: rust, texture_scale: 0.8, roughness: 0.6}
    keel_block:  {base_colour: [110, 92, 72], secondary_colour: [68, 54, 40], texture: concrete, texture_scale: 0.4, roughness: 1.0}
    pontoon_orange: {base_colour: [230, 110, 30], texture: paint, texture_scale: 0.8, roughness: 0.5}
    dredge_pipe: {base_colour: [225, 200, 40], secondary_colour: [120, 90, 50], texture: rust, texture_scale: 0.5, roughness: 0.6}
    trailer_grey: {base_colour: [150, 155, 160], texture: metal, texture_scale: 1.0, roughness: 0.6}
    gas_green:   {base_colour: [40, 110, 60], texture: paint, texture_scale: 0.4, roughness: 0.5}

  objects:
    - {name: dock_floor, type: box, class: floor, material: dock_floor, min: [-5.0, -5.0, -1.0], max: [115.0, 31.0, 0.0]}
    - {name: south_toe, type: box, class: harbor_wall, material: toe, min: [-5.0, -4.0, -1.0], max: [115.0, 0.6, 1.0]}
    - {name: south_piling, type: box, class: harbor_wall, material: sheet_pile, min: [-5.0, -4.0, 1.0], max: [115.0, 0.0, 7.8]}
    - {name: north_toe, type: box, class: harbor_wall, material: toe, min: [-5.0, 25.4, -1.0], max: [115.0, 30.0, 1.0]}
    - {name: north_piling, type: box, class: harbor_wall, material: sheet_pile, min: [-5.0, 26.0, 1.0], max: [115.0, 30.0, 7.8]}
    - {name: head_wall,  type: box, class: harbor_wall, material: sheet_pile, min: [-4.0, 0.0, -1.0], max: [0.0, 26.0, 7.8]}
    - {name: dock_gate,  type: box, class: harbor_wall, material: gate_steel, min: [110.0, 0.0, -1.0], max: [113.0, 26.0, 7.8]}

    # The dredger: 82 m from x = 14, accommodation forward, hopper amidships, drag arm aside.
    - {name: hull, type: hull, class: vessel, material: hull_brown, stern_keel: [14.0, 13.5, 1.0], yaw_deg: -1.5,
       length: 82.0, beam: 16.0, depth: 6.0, bow_fraction: 0.3, bilge_exponent: 4.0, sheer: 0.8}
    - {name: hopper, type: box, class: vessel, material: hopper_grey, min: [26.0, 8.5, 7.0], max: [66.0, 18.5, 8.2]}
    - {name: accommodation, type: box, class: vessel, material: house_cream, min: [70.0, 7.0, 7.0], max: [84.0, 20.0, 12.0]}
    - {name: bridge, type: box, class: vessel, material: house_cream, min: [76.0, 6.5, 12.0], max: [83.0, 20.5, 14.5]}
    - {name: gantry, type: box, class: vessel, material: gantry_yellow, min: [30.0, 5.0, 7.0], max: [31.0, 6.0, 13.0],
       repeat: {count: 3, offset: [14.0, 0.0, 0.0]}}
    - {name: drag_arm, type: box, class: vessel, material: pipe_black, min: [28.0, 4.6, 5.5], max: [64.0, 5.6, 6.5]}
    - {name: aft_winch, type: box, class: vessel, material: gantry_yellow, min: [17.0, 10.0, 7.0], max: [22.0, 17.0, 9.0]}
    - {name: keel_block, type: box, class: unknown, material: keel_block, min: [17.0, 12.5, 0.0], max: [18.4, 14.5, 1.0],
       repeat: {count: 10, offset: [7.0, 0.0, 0.0]}}

    # Pontoons and pipe sections by the north wall, a welding trailer and gas racks.
    - {name: pontoons, type: cylinder, class: unknown, material: pontoon_orange, movable: true, base: [20.0, 23.0, 0.0], radius: 0.9, height: 1.8,
       repeat: {count: 5, offset: [3.0, 0.0, 0.0]}}
    - {name: dredge_pipes, type: box, class: unknown, material: dredge_pipe, movable: true, min: [50.0, 22.0, 0.0], max: [62.0, 23.0, 1.0],
       repeat: {count: 3, offset: [0.0, 0.0, 1.0]}}
    - {name: welding_trailer, type: box, class: unknown, material: trailer_grey, movable: true, min: [90.0, 2.0, 0.0], max: [95.0, 4.2, 2.6]}
    - {name: gas_racks, type: cylinder, class: unknown, material: gas_green, movable: true, base: [6.0, 3.0, 0.0], radius: 0.25, height: 1.5,
       repeat: {count: 6, offset: [0.6, 0.0, 0.0]}}
