# The semantic octree and the fusion of frames into it (docs/architecture.md, Fusion). The depth
# noise model (sigma_a = lambda_a * r^2) is the camera's: camera.depth_noise_lambda_a.
mapping:
  resolution: 0.4               # m, voxel edge (paper)
  fusion_mode: semantic         # octomap (OctoMap's hit/miss, parity baseline) | geometric | semantic
  # Update of voxels a ray traverses, in (0, 0.5). 0.45 rather than OctoMap's 0.4: a hull voxel
  # that a surface crosses only in a corner (the bilge, the sloped bottom) is crossed in its
  # empty part by rays that pass under or beside it, and at 0.4 those misses clear it faster
  # than its own returns mark it; on the same flight 0.45 keeps 0.793 of the observable vessel
  # covered against 0.761 (docs/exploration.md).
  p_free: 0.45
  p_hit_max: 0.7                # cap of the CDF endpoint probability, in (0.5, 1)
  # Free rays stop this many sigma_a(r) short of their return (or of max_range for a no-return
  # pixel): a return that noise puts behind its surface, or beyond max_range, does not clear
  # the surface. 0: rays to the endpoint voxel (the paper). 2 keeps 0.973 of the observable
  # vessel covered on the hand-made survey against 0.908 at 0 (docs/survey_yardstick.md).
  free_ray_margin_sigmas: 2.0
  # Where an endpoint voxel's free ray ends: voxel_centre (OctoMap's discretized insert) or
  # nearest_return (the voxel's nearest return, the line of a real pixel ray: it clears no
  # neighbouring surface voxel that no ray of the frame crossed). The octomap mode keeps the centre.
  ray_end: nearest_return
  # An occupied voxel ignores a frame's miss when the frame has a return in a neighbouring voxel
  # at most as far from the camera as its centre: that ray grazes a surface at its depth, through
  # the empty part of a voxel the surface clips. Misses in front of the frame's surface still
  # clear. Seeds 0-2, 700 iterations: 0.923 of the observable vessel against 0.892 without,
  # for about 15 % more occupied voxels off the ground-truth surface (docs/exploration.md).
  keep_grazed: true
  octomap_prob_hit: 0.7         # octomap mode only
  octomap_prob_miss: 0.4        # octomap mode only
  clamp_min: 0.12               # occupancy probability clamping (paper)
  clamp_max: 0.97
  occupied_threshold: 0.7       # P_occ: occupied above it (paper)
  # Stored class probabilities never drop below it (the paper: 1e-3; 1e-4 remembers more of a
  # flight, chosen with the mixing below on the validation flights, docs/models/training_log.md).
  class_probability_floor: 0.0001
  # Each frame's class measurement of a voxel is (1 - a) q + a / K, q the network's: the
  # frames of a flight repeat each other's mistakes, and a bounds what one says (0 = the
  # paper's Bayes product of q). At 0.6 and 0.9 the planner, whose semantic gain reads the
  # classes' entropy, revisits seen hull instead of exploring (docs/models/training_log.md,
  # "In the map").
  class_measurement_mixing: 0.3
