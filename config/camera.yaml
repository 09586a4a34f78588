# Forward-looking RGB-D camera (docs/architecture.md, Conventions, Sensor model). Image size as the
# paper (512 x 288).
camera:
  width: 512
  height: 288
  hfov_deg: 90.0
  min_range: 0.3              # m; closer returns are invalid
  max_range: 10.0             # m; farther returns are "no return" (depth 0); (min_range, 1000]
  rate_hz: 10.0               # frames per second, [0.01, 1000]
  depth_noise_lambda_a: 0.005 # axial noise sigma = lambda_a * r^2 (m); 0 = exact depth
  mount:                      # camera on the body: position (m) and roll/pitch/yaw (deg)
    translation: [0.1, 0.0, 0.0]
    rpy_deg: [0.0, 0.0, 0.0]  # positive pitch tilts the camera down
