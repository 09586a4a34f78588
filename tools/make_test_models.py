#!/usr/bin/python3
"""Writes the tiny ONNX models of tests/data/segmentation/ that the C++ tests load:

  tiny_five.onnx      1x3x16x32 -> 1x5x16x32: a fixed 1x1 convolution and softmax, a valid
                      model small enough for fast tests of resizing and of the class checks;
  three_classes.onnx  the same with 3 output planes (its sidecar claims the 5 shipyard
                      classes, so the C++ side must reject the output shape);
  no_softmax.onnx     5 planes without softmax (must be rejected: they do not sum to one);
  nan_weights.onnx    tiny_five with a NaN bias, as corrupt weights give: every output is NaN
                      (must be rejected, though NaN passes a test of the minimum and maximum);
  tiny_five_on_grid.onnx, tiny_five_int8.onnx
                      tiny_five with its weights rounded to their int8 grid, stored as fp32
                      and as int8 (onnx_export.py --weights int8): OpenCV must load the
                      second and compute the first's function.

Each gets a sidecar <name>.json like the real export's. Run from the repository root:
  /usr/bin/python3 tools/make_test_models.py
"""

import json
import os

import onnx
import torch
import torch.nn as nn

from int8_weights import quantize_network_, store_weights_as_int8

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "segmentation")
CLASSES = ["sky", "floor", "vessel", "harbor_wall", "unknown"]
SHAPE = (1, 3, 16, 32)


def model(planes, softmax, nan_bias=False):
    torch.manual_seed(0)
    conv = nn.Conv2d(3, planes, 1)
    with torch.no_grad():
        # Each class responds to one colour channel mix, so outputs differ across the image.
        conv.weight.copy_(torch.linspace(-0.02, 0.02, planes * 3).view(planes, 3, 1, 1))
        conv.bias.copy_(torch.linspace(-1.0, 1.0, planes))
        if nan_bias:
            conv.bias[0] = float("nan")
    layers = [conv] + ([nn.Softmax(dim=1)] if softmax else [])
    return nn.Sequential(*layers).eval()


def write(name, net, int8=False):
    path = os.path.join(OUT, name + ".onnx")
    torch.onnx.export(net, torch.zeros(SHAPE), path, opset_version=13, input_names=["bgr"],
                      output_names=["probabilities"])
    if int8:
        model = onnx.load(path)
        store_weights_as_int8(model)
        onnx.checker.check_model(model)
        onnx.save(model, path)
    with open(os.path.join(OUT, name + ".json"), "w") as f:
        json.dump({"classes": CLASSES, "input": list(SHAPE), "note": "test model: tools/make_test_models.py"}, f, indent=1)
        f.write("\n")


def main():
    os.makedirs(OUT, exist_ok=True)
    write("tiny_five", model(5, True))
    write("three_classes", model(3, True))
    write("no_softmax", model(5, False))
    write("nan_weights", model(5, True, nan_bias=True))
    on_grid = model(5, True)
    quantize_network_(on_grid)
    write("tiny_five_on_grid", on_grid)
    write("tiny_five_int8", on_grid, int8=True)
    print("wrote tiny_five, three_classes, no_softmax, nan_weights, tiny_five_on_grid, tiny_five_int8 to",
          os.path.normpath(OUT))


if __name__ == "__main__":
    main()
