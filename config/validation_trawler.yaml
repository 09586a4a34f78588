# The trawler validation dock (scenes/validation/dock_trawler.yaml: no training run renders it)
# as a whole mission, rendered as written: `semex map --config config/validation_trawler.yaml
# --waypoints config/waypoints/trawler_dock_loop.txt` measures a model's map in a dock it has
# not seen without touching the test dock, so that runs can be chosen on their maps too
# (docs/models/training_log.md, "Choosing between runs"). Everything but the scene and the
# planner's bounds is the default mission's.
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
  - scenes/validation/dock_trawler.yaml
planner:
  # This dock is 95 x 24 m: its bounds, as planner.yaml's, 0.5 m clear of the walls and 1 m
  # above the floor.
  bounds: {min: [0.5, 0.5, 1.0], max: [94.5, 23.5, 6.5]}
