"""Convolution weights stored as int8 in an exported BiSeNet (onnx_export.py --weights int8).

OpenCV 4.6 loads neither fp16 nor DequantizeLinear weights, but it folds a Cast of a constant
at import, and a Mul by a per-channel constant after a conv is a Scale layer. So each conv
y = W * x + b is written as
    q (INT8 initializer) -> Cast(float) -> Conv(x, q, b / s) -> Mul(s as 1 x C x 1 x 1)
with s = max |W| / 127 over each output channel and q = round(W / s): the same function when
W lies on that grid. The network is put on the grid in PyTorch first (quantize_network_), so that the reference output written beside the model is the
int8 network's own; store_weights_as_int8 then only changes how the graph stores it, and
refuses weights that are not on their grid.

A quarter of the bytes: the 8 MB bound on a shipped model file holds about 8 M weights instead of
2 M. Computation stays fp32.
"""

import numpy as np
import onnx
import torch
import torch.nn as nn
from onnx import helper, numpy_helper

from bisenet import folded

LEVELS = 127  # symmetric: q in [-127, 127]


def channel_grid(weight, axis):
    """(q as int8, s as float32 per channel along `axis`) of a float weight array."""
    w = np.asarray(weight, dtype=np.float64)
    moved = np.moveaxis(w, axis, 0).reshape(w.shape[axis], -1)
    peak = np.abs(moved).max(axis=1) if moved.size else np.zeros(w.shape[axis])
    scale = np.where(peak > 0.0, peak / LEVELS, 1.0).astype(np.float32)
    shape = [1] * w.ndim
    shape[axis] = -1
    q = np.clip(np.rint(w / scale.astype(np.float64).reshape(shape)), -LEVELS, LEVELS)
    return q.astype(np.int8), scale


def _on_grid(weight, axis):
    """`weight` rounded to its per-channel int8 grid, as a float32 tensor."""
    q, scale = channel_grid(weight.detach().cpu().numpy(), axis)
    shape = [1] * weight.dim()
    shape[axis] = -1
    return torch.from_numpy(q.astype(np.float32) * scale.reshape(shape))


def quantize_network_(net, skip=()):
    """Folds every BatchNorm into the conv before it (the BatchNorm left as the identity plus
    the folded bias, as onnx_import.load_onnx_weights does) and rounds each Conv2d's weights
    to their int8 grid, except the modules named in `skip`. In place; returns the number of
    convs rounded."""
    from onnx_import import _conv_batchnorm_pairs  # which imports this module
    modules = dict(net.named_modules())
    rounded = 0
    with torch.no_grad():
        for conv_name, bn_name in _conv_batchnorm_pairs(net).items():
            conv = modules[conv_name]
            if bn_name is not None:
                bn = modules[bn_name]
                weight, bias = folded((conv, bn))
                conv.weight.copy_(weight)
                if conv.bias is not None:
                    conv.bias.zero_()
                bn.weight.fill_(1.0)
                bn.bias.copy_(bias)
                bn.running_mean.zero_()
                bn.running_var.fill_(1.0 - bn.eps)
            if conv_name in skip:
                continue
            conv.weight.copy_(_on_grid(conv.weight, 0))
            rounded += 1
    return rounded


def store_weights_as_int8(model, tolerance=1e-3):
    """Rewrites every Conv of `model` (an onnx ModelProto) to hold its weight as INT8 (see
    the module's docstring); ConvTranspose nodes keep fp32 weights (the refinements' 4x4
    deconvolutions: each tap of theirs is a sum of up to four of the 3x3 conv's, which
    exceeds int8 on the 3x3 conv's grid, and a kernel rounded on a grid of its own is not
    one that 3x3 taps give, so onnx_import could not take it back exactly). A weight more than `tolerance` of a grid step
    off its grid is an error: the graph would no longer compute the reference's function.
    Returns the number of nodes rewritten."""
    graph = model.graph
    inits = {t.name: t for t in graph.initializer}
    uses = {}
    for node in graph.node:
        for name in node.input:
            uses[name] = uses.get(name, 0) + 1
    nodes = []
    drop = set()
    rewritten = 0
    for node in graph.node:
        if node.op_type != "Conv" or node.input[1] not in inits:
            nodes.append(node)
            continue
        weight_name = node.input[1]
        if uses[weight_name] != 1:
            raise ValueError("%s: weight %s is shared by %d nodes" % (node.name, weight_name, uses[weight_name]))
        axis = 0  # output channels
        weight = numpy_helper.to_array(inits[weight_name]).astype(np.float64)
        q, scale = channel_grid(weight, axis)
        shape = [1] * weight.ndim
        shape[axis] = -1
        off = np.abs(weight - q.astype(np.float64) * scale.astype(np.float64).reshape(shape))
        worst = float((off / scale.astype(np.float64).reshape(shape)).max()) if off.size else 0.0
        if worst > tolerance:
            raise ValueError("%s: weight %s is %.3g of a grid step off its int8 grid (quantize the "
                             "network first)" % (node.name, weight_name, worst))
        drop.add(weight_name)
        q_name, float_name = weight_name + "_int8", weight_name + "_from_int8"
        graph.initializer.append(numpy_helper.from_array(q, q_name))
        nodes.append(helper.make_node("Cast", [q_name], [float_name], to=onnx.TensorProto.FLOAT,
                                      name=node.name + "_weight_cast"))
        inputs = [node.input[0], float_name]
        if len(node.input) > 2 and node.input[2]:
            bias_name = node.input[2]
            if uses[bias_name] != 1:
                raise ValueError("%s: bias %s is shared" % (node.name, bias_name))
            bias = numpy_helper.to_array(inits[bias_name]).astype(np.float64)
            drop.add(bias_name)
            scaled_name = bias_name + "_over_scale"
            graph.initializer.append(numpy_helper.from_array((bias / scale).astype(np.float32), scaled_name))
            inputs.append(scaled_name)
        unscaled, scale_name = node.output[0] + "_unscaled", weight_name + "_scale"
        graph.initializer.append(numpy_helper.from_array(scale.reshape(1, -1, 1, 1), scale_name))
        conv = onnx.NodeProto()
        conv.CopyFrom(node)
        del conv.input[:]
        conv.input.extend(inputs)
        conv.output[0] = unscaled
        nodes.append(conv)
        nodes.append(helper.make_node("Mul", [unscaled, scale_name], [node.output[0]], name=node.name + "_scale"))
        rewritten += 1
    keep = [t for t in graph.initializer if t.name not in drop]
    del graph.initializer[:]
    graph.initializer.extend(keep)
    del graph.node[:]
    graph.node.extend(nodes)
    return rewritten


def float_conv_weights(model):
    """{Conv or ConvTranspose node name: (weight, bias or None)} as float32 arrays, whichever
    way the file stores them: fp32 initializers, or int8 ones under a Cast with the scale in
    the Mul after the node (store_weights_as_int8). For onnx_import.load_onnx_weights."""
    graph = model.graph
    inits = {t.name: numpy_helper.to_array(t) for t in graph.initializer}
    producer = {out: node for node in graph.node for out in node.output}
    consumers = {}
    for node in graph.node:
        for name in node.input:
            consumers.setdefault(name, []).append(node)
    weights = {}
    for node in graph.node:
        if node.op_type not in ("Conv", "ConvTranspose"):
            continue
        bias = np.array(inits[node.input[2]]) if len(node.input) > 2 and node.input[2] else None
        if node.input[1] in inits:
            weights[node.name] = (np.array(inits[node.input[1]]), bias)
            continue
        cast = producer.get(node.input[1])
        after = consumers.get(node.output[0], [])
        if (cast is None or cast.op_type != "Cast" or cast.input[0] not in inits or len(after) != 1
                or after[0].op_type != "Mul"):
            raise ValueError("%s: its weight is neither an initializer nor an int8 one under a Cast "
                             "with a Mul by the scale after the node" % node.name)
        scale_name = next((n for n in after[0].input if n in inits), None)
        if scale_name is None:
            raise ValueError("%s: the Mul after it has no constant scale" % node.name)
        q = np.array(inits[cast.input[0]]).astype(np.float32)
        axis = 0 if node.op_type == "Conv" else 1
        scale = np.array(inits[scale_name], dtype=np.float32).reshape(-1)
        if scale.size != q.shape[axis]:
            raise ValueError("%s: %d scales for %d output channels" % (node.name, scale.size, q.shape[axis]))
        shape = [1] * q.ndim
        shape[axis] = -1
        weights[node.name] = (q * scale.reshape(shape), None if bias is None else bias * scale)
    return weights
