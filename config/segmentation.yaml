# Segmentation (docs/architecture.md, Segmentation). Read by semex::SegmentationConfig.
segmentation:
  # `onnx`: our BiSeNet (models/, trained by tools/train_bisenet.py) run with OpenCV DNN;
  # `oracle`: the simulator's ground-truth labels as class probabilities.
  backend: onnx
  onnx:
    model: ../models/bisenet_shipyard.onnx  # relative to this file; bisenet_shipyard.json beside it
    threads: 2            # OpenCV worker threads (0 = OpenCV's default)
  oracle:
    confidence: 0.8       # probability given to the labelled class; the rest shared evenly
    confusion: 0.0        # probability that a tile is labelled as another class
    confusion_block: 16   # tile size (pixels) of those mistakes
