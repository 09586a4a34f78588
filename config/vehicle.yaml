# The simulated vehicle: a kinematic multirotor (no roll/pitch) that flies straight legs
# between waypoints, stopping at each one. Read by semex::VehicleConfig.
vehicle:
  v_max: 1.0               # m/s, top speed; slow, as the paper's drone; (0, 50]
  a_max: 1.0               # m/s^2, for speeding up and braking (trapezoidal speed profile); (0, 50]
  yaw_rate_max_deg: 45.0   # degrees/s, turn rate about the world z axis; (0, 720]
  position_tolerance: 0.05 # m, a waypoint is reached within this distance (and slow) ...
  yaw_tolerance_deg: 2.0   # degrees, ... and within this yaw of it; must be < 180
  body_half_extents: [0.3, 0.3, 0.15]  # m, bounding box half sizes in the body frame
                                       # (x forward, y left, z up), for collision checks
