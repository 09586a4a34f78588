# Map quality measures. metrics.observable: the observable ground truth, the surface voxels
# some pose inside planner.bounds sees (coverage_observable in summary.json and metrics.csv).
metrics:
  observable:
    min_incidence_deg: 10.0  # the viewing ray meets the face at least this far from its plane
    pose_spacing: 0.5        # m, lattice step of the vehicle centres searched
    samples_per_face: 4      # face samples tried per voxel and face normal
    cache_dir: ""            # "": $SEMEX_CACHE_DIR, else $XDG_CACHE_HOME/semex, else ~/.cache/semex
