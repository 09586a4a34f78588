# Depth + class-probability planes -> semantic point cloud (docs/architecture.md, Fusion). Range
# limits come from camera.yaml (min_range, max_range).
projection:
  pixel_stride: 1              # use every n-th pixel in u and v; 1 = every pixel, in [1, 64]
  downsample_voxel: 0.0        # m; merge returns in one world voxel (centroid, geometric-mean classes); 0 = off
  # No-return pixels (depth 0, NaN, +inf) clear free space up to max_range. On for the
  # simulator, where no return means sky or a surface beyond max_range: without it the
  # space towards the sky is never observed and stays unknown (and unflyable) forever.
  # Turn it off for a sensor that also loses returns on dark or specular surfaces.
  no_return_as_free: true
  # A frame without a single return whose depth holds NaN, inf or negative values is a sensor
  # dropout: rejected (no_valid_depth) rather than allowed to clear its whole frustum. A frame
  # of zeros only (nothing within range: the sky) is kept.
  reject_without_returns: true
  probability_tolerance: 0.001 # largest |sum of the class planes - 1| at a pixel before the frame is rejected
