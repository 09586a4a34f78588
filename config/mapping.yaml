# The semantic octree and the fusion of frames into it (DESIGN §4). The depth noise model
# (sigma_a = lambda_a * r^2) is the camera's: camera.depth_noise_lambda_a.
mapping:
  resolution: 0.4               # m, voxel edge (paper)
  fusion_mode: semantic         # octomap (OctoMap's hit/miss, parity baseline) | geometric | semantic
  p_free: 0.4                   # update of voxels a ray traverses, in (0, 0.5)
  p_hit_max: 0.7                # cap of the CDF endpoint probability, in (0.5, 1)
  octomap_prob_hit: 0.7         # octomap mode only
  octomap_prob_miss: 0.4        # octomap mode only
  clamp_min: 0.12               # occupancy probability clamping (paper)
  clamp_max: 0.97
  occupied_threshold: 0.7       # P_occ: occupied above it (paper)
  class_probability_floor: 0.001 # stored class probabilities never drop below it
