# Segmentation (DESIGN §1). Read by semex::SegmentationConfig.
segmentation:
  # `oracle`: the simulator's ground-truth labels as class probabilities (the network
  # backend `onnx` comes with the segmentation model).
  backend: oracle
  oracle:
    confidence: 0.8       # probability given to the labelled class; the rest shared evenly
    confusion: 0.0        # probability that a tile is labelled as another class
    confusion_block: 16   # tile size (pixels) of those mistakes
