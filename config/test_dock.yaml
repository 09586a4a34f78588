# The unseen test dock (scenes/shipyard_test.yaml: the segmentation test split's scene, which
# training never renders) as a whole mission: `semex map --config config/test_dock.yaml
# --waypoints config/waypoints/test_dock_loop.txt` measures how far the map's fusion cleans up
# the network's errors where they are many (docs/models/training_log.md), and `semex run --config
# config/test_dock.yaml` explores it. Everything but the scene and the planner's bounds is the
# default mission's.
include:
  - classes.yaml
  - camera.yaml
  - vehicle.yaml
  - domain_randomization.yaml
  - segmentation.yaml
  - projection.yaml
  - mapping.yaml
  - planner.yaml
  - pipeline.yaml
  - metrics.yaml
  - scenes/shipyard_test.yaml
planner:
  # This dock is 120 x 28 m (the default's 145 x 30): its bounds, as planner.yaml's, 0.5 m
  # clear of the walls and 1 m above the floor.
  bounds: {min: [0.5, 0.5, 1.0], max: [119.5, 27.5, 7.5]}
