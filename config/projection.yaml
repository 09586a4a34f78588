# Depth + class-probability planes -> semantic point cloud (DESIGN §1, §4). Range limits
# come from camera.yaml (min_range, max_range).
projection:
  pixel_stride: 1              # use every n-th pixel in u and v; 1 = every pixel, in [1, 64]
  downsample_voxel: 0.0        # m; merge returns in one world voxel (centroid, geometric-mean classes); 0 = off
  no_return_as_free: false     # no-return pixels (depth 0, NaN, +inf) clear free space up to max_range
  probability_tolerance: 0.001 # largest |sum of the class planes - 1| at a pixel before the frame is rejected
