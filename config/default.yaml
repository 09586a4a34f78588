# semex default configuration: the shipyard mission. Every key of the included files can be
# overridden here or on the command line with --set key.path=value.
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
  - scenes/shipyard.yaml
