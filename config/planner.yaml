# The receding-horizon next-best-view planner (after nbvplanner). Read by
# semex::PlannerConfig. Gains are in unknown-voxel units: one never-observed voxel = 1.
planner:
  # The mission: the most planning iterations flown (`semex run --iterations N` overrides)
  # and, optionally, the start pose, e.g. start: {position: [13, 3, 3], yaw_deg: 30}
  # (without it: the scene's default_viewpoint, by the vessel's stern quarter). 500 edges of
  # at most 1.5 m fly about 720 m, 1.6 x the hand-made survey's L*: the vessel weights cover
  # 0.87 of the observable vessel by 460 iterations and about 0.89 at 700 (docs/exploration.md).
  iterations: 500
  # Per-voxel information gain: bircher (unknown voxels), occupancy (entropy),
  # semantic (the paper: H_o * sum_k w_k H_s,k) or semantic_frontier (ours, the default:
  # Bircher's gain with each unknown voxel weighted by the class of the mapped surface it
  # continues, open space as the least relevant class; with uniform weights it is Bircher's
  # gain; see include/semex/planning/information_gain.hpp).
  gain: semantic_frontier
  # One weight per class of classes.yaml (sky, floor, vessel, harbor_wall, unknown); sum 1.
  class_weights: [0.1, 0.1, 0.6, 0.1, 0.1]
  # Where the vehicle's centre may fly (m); inside the workspace, clear of floor and walls
  # (without it: the workspace less the vehicle's box).
  bounds: {min: [0.5, 0.5, 1.0], max: [144.5, 29.5, 7.5]}
  extension_range: 1.5     # m, longest RRT edge
  initial_nodes: 30        # nodes grown before the best branch may be taken
  max_nodes: 300           # cutoff while no node has gain above gain_threshold
  sample_radius: 0.0       # m around the vehicle; 0 = the whole bounds (nbvplanner)
  gain_range: 6.0          # m, voxels farther from the camera add no view gain
  degressive_lambda: 0.5   # node gain weight exp(-lambda * path length)
  gain_threshold: 5.0      # done when no node sees this much (unknown-voxel units)
  unknown_is_obstacle: true  # collision checks avoid unknown space, as a real drone must
  # m of clearance every collision check keeps around the vehicle's box (the body at every
  # yaw), for tracking error and for a map that places a surface only to within a voxel;
  # the observable ground truth uses the same box. It keeps the vehicle out of the 5 cm gap
  # under the default hull (flat bottom at 1.2 m, box top at 1.15 m from bounds.min.z).
  safety_margin: 0.2
  yaw_mode: random         # random (nbvplanner), best_sector (each node's best) or best_next (random in the tree, the next pose's best)
  yaw_sectors: 16          # candidate yaws for best_sector
  initial_turn_deg: 360.0  # turn on the spot at start to map the surroundings
  backoff_distance: 2.0    # m flown back along the path when stuck
  max_stuck: 5             # consecutive stuck plans before the mission ends "stuck"
  surface_radius: 2        # semantic_frontier: voxels within which an unknown voxel continues a surface
  # Global re-positioning when the local tree finds no view above gain_threshold: fly to
  # the best viewpoint of the frontier clusters through the mapped free space.
  global:
    enabled: true
    cluster_size: 2.4        # m, frontier cells are grouped in cubes of this edge
    standoffs: [2.5, 4.0]    # m, horizontal distance of a cluster's candidate viewpoints
    azimuths: 8              # bearings around the cluster
    height_offsets: [0.0, -1.5, 1.5]  # m above the cluster's centroid (clamped to bounds)
    clusters_per_round: 8    # clusters whose viewpoints are scored at a time
    distance_lambda: 0.05    # 1/m: utility = view gain * exp(-lambda * flight distance)
    max_failures: 2          # a goal reached or abandoned this often is set aside
    # Also plan globally every N local steps, and fly the global goal when it beats the local
    # tree (0: only when the tree finds nothing). The RRT's random samples seldom land where a
    # frontier cluster's viewpoints are; at 5 the vessel weights cover 0.772 of the observable
    # vessel in 300 iterations against 0.598 without (docs/exploration.md).
    compare_every: 5
