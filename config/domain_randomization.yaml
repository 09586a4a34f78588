# Domain randomisation for dataset rendering (semex dataset, a later issue): appearance
# only, never geometry, seeded per image. Read by semex::DomainRandomizationConfig.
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
