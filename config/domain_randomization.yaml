# Domain randomisation for dataset rendering (semex dataset): appearance (colours, textures,
# light, haze, exposure), geometry (placement jitter of `movable` objects, clutter) and the
# camera (height, pitch). Seeded per image; labels and depth are rendered from the variant,
# so they stay true. Read by semex::DomainRandomizationConfig.
domain_randomization:
  texture_colours: true      # per-material brightness and tint jitter
  colour_jitter: 0.15        # relative, per channel
  texture_scales: true       # texture feature size times a factor in [min, max]
  texture_scale_min: 0.6
  texture_scale_max: 1.6
  lighting: true             # sun anywhere in azimuth, elevation/intensity/ambient in range
  sun_elevation_min_deg: 20.0
  sun_elevation_max_deg: 80.0
  sun_intensity_min: 0.6
  sun_intensity_max: 1.3
  ambient_scale_min: 0.7
  ambient_scale_max: 1.3
  haze: true                 # haze density uniform in [0, max] (1/m)
  haze_density_max: 0.02
  exposure: true             # exposure gain in [min, max]
  exposure_min: 0.7
  exposure_max: 1.4
  sky: true                  # sky (horizon, zenith), haze and sun colours
  sky_saturation_max: 0.5    # horizon: any hue, saturation in [0, max]
  sky_value_min: 0.45        # horizon brightness in [min, max]
  sky_value_max: 0.95
  sun_warmth_max: 0.6        # sun from white (0) to deep orange (1)
  colour_swap_probability: 0.6  # per material: entirely random base/secondary/band colours
  camera_pose: true          # dataset poses: height above the floor and pitch in range
  camera_height_min: 0.6     # m
  camera_height_max: 7.5
  camera_pitch_min_deg: -15.0  # positive = looking down
  camera_pitch_max_deg: 35.0
  look_at_probability: 0.5   # else a random yaw: look at a random point of this class
  look_at_class: vessel
  # Close views (a survey flight's frames: a stretch of hull a few metres away). Off here so
  # that the documented renders stay as they were; a render asks for them with
  # --set domain_randomization.close_view_probability=0.5
  close_view_probability: 0.0
  close_view_distance_min: 2.0  # m from the surface looked at
  close_view_distance_max: 6.0
  placement_jitter: true     # objects marked `movable: true` shift horizontally
  placement_jitter_m: 1.5    # up to this much on x and y
  hull_shape: true           # hulls: length, beam, depth scaled, bow/bilge/sheer drawn anew
  hull_scale: 0.15           # up to +-15 % on length, beam and depth
  texture_swap_probability: 0.4  # per material: another texture kind (paint, rust, ...)
  # Vessel and harbour walls painted alike (one takes the other's largest material's colours
  # and texture) in this share of the images: only shape and context then tell them apart.
  # Off here, as close views; a render asks for it with
  # --set domain_randomization.shared_appearance_probability=0.5
  shared_appearance_probability: 0.0
  shared_appearance_class: harbor_wall
  clutter: true              # extra boxes and cylinders of class unknown on the floor
  clutter_count_max: 12      # 0..max per image
  clutter_size_min: 0.3      # m, each edge
  clutter_size_max: 2.5
