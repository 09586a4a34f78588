"""Imports the weights of an exported BiSeNet (models/*.onnx) back into the PyTorch network,
so that training can go on from a shipped model whose checkpoint is gone
(train_bisenet.py --init MODEL.onnx).

The export folds every BatchNorm into the convolution before it (torch.onnx in eval mode),
so each Conv node holds W' = W * gamma / sqrt(var + eps) and b' = beta - mean * gamma /
sqrt(var + eps). The split back is not unique; this one keeps the network's output exact and
makes training-mode BatchNorm start where the model stands:
  1. every conv takes W', every BatchNorm after it the identity with bias b' (gamma 1,
     mean 0, var 1 - eps), which reproduces the exported network exactly;
  2. the per-channel mean m and variance v of each BatchNorm's input are measured on
     calibration images;
  3. each BatchNorm becomes mean m, var v, gamma sqrt(v + eps), beta b' + m: in eval mode
     still exactly z + b', and in training mode, where a batch's own statistics (close to
     m and v) replace the running ones, close to it.
Conv nodes are matched to modules by the module path torch.onnx writes into each node's name
(/net/context/backbone/stem/stem.0/stem.0.0/Conv -> context.backbone.stem.0.0); the weight
shapes are checked. In exports whose refinements are deconvolutions, the two ConvTranspose
nodes are named as the convs they replace (/net/context/refine16/refine16.0/ConvTranspose)
and give back their 3x3 weights (bisenet.upsample_as_deconvolution, inverted). The auxiliary
heads are not in the export and keep their fresh weights.
"""

import json
import os

import numpy as np
import onnx
import torch
import torch.nn as nn

from bisenet import DECONV_TO_TAPS, DeployedBiSeNet, build, normalise
from int8_weights import float_conv_weights


def _taps_from_deconvolution(kernel):
    """The 3x3 conv weight (out, in, 3, 3) whose nearest-upsampled conv a 4x4 deconvolution
    kernel (in, out, 4, 4) computes (bisenet.upsample_as_deconvolution, inverted)."""
    m = torch.tensor(DECONV_TO_TAPS, dtype=kernel.dtype)
    return torch.einsum("dk,el,iokl->oide", m, m, kernel)


def _conv_module_path(node_name):
    """'/net/context/backbone/stem/stem.0/stem.0.0/Conv' -> 'context.backbone.stem.0.0'."""
    parts = [p for p in node_name.split("/") if p]
    if len(parts) < 3 or parts[0] != "net" or not parts[-1].startswith("Conv"):
        raise ValueError("Conv node '%s' does not name a module of the network" % node_name)
    # Each level is an attribute name, except that a Sequential's children are named by their
    # dotted path from it: ['context', 'backbone', 'stem', 'stem.0', 'stem.0.0'], or
    # ['stage16_more', 'stage16_more.0', 'conv1', 'conv1.0'] for a block inside a Sequential.
    # A level that extends the one before replaces it.
    path = []
    for p in parts[1:-1]:
        if path and p.startswith(path[-1] + "."):
            path[-1] = p
        else:
            path.append(p)
    return ".".join(path)


def _conv_batchnorm_pairs(net):
    """{conv module name: the BatchNorm2d that follows it in the same Sequential, or None}."""
    pairs = {}
    for name, module in net.named_modules():
        if isinstance(module, nn.Conv2d):
            pairs.setdefault(name, None)
        if isinstance(module, nn.Sequential):
            children = list(module.named_children())
            for (a, ma), (b, mb) in zip(children, children[1:]):
                if isinstance(ma, nn.Conv2d) and isinstance(mb, nn.BatchNorm2d):
                    pairs[(name + "." if name else "") + a] = (name + "." if name else "") + b
    return pairs


def load_onnx_weights(net, onnx_path):
    """Step 1: the exported weights into `net`, BatchNorms as identity plus bias. Returns the
    BatchNorm module names it set."""
    model = onnx.load(onnx_path)
    stored = float_conv_weights(model)  # fp32 or int8 storage (int8_weights.py)
    modules = dict(net.named_modules())
    pairs = _conv_batchnorm_pairs(net)
    seen = set()
    batchnorms = []
    for node in model.graph.node:
        if node.op_type == "BatchNormalization":
            raise ValueError("%s: unfused BatchNormalization node %s is not supported" %
                             (onnx_path, node.name))
        if node.op_type not in ("Conv", "ConvTranspose"):
            continue
        path = _conv_module_path(node.name)
        if path not in modules or not isinstance(modules[path], nn.Conv2d):
            raise ValueError("%s: %s node %s maps to '%s', not a conv of the network" %
                             (onnx_path, node.op_type, node.name, path))
        conv = modules[path]
        weight, bias = stored[node.name]
        weight = torch.from_numpy(weight)
        if node.op_type == "ConvTranspose":
            if weight.dim() != 4 or tuple(weight.shape[2:]) != (4, 4):
                raise ValueError("%s: %s has kernel shape %s, not a 4x4 deconvolution" %
                                 (onnx_path, node.name, tuple(weight.shape)))
            weight = _taps_from_deconvolution(weight)
        if tuple(weight.shape) != tuple(conv.weight.shape):
            raise ValueError("%s: %s has weight shape %s, the network's %s is %s" %
                             (onnx_path, node.name, tuple(weight.shape), path, tuple(conv.weight.shape)))
        bias = torch.from_numpy(bias) if bias is not None else None
        with torch.no_grad():
            conv.weight.copy_(weight)
            bn_name = pairs.get(path)
            if bn_name is None:
                if (bias is None) != (conv.bias is None):
                    raise ValueError("%s: %s bias does not match the network's %s" % (onnx_path, node.name, path))
                if bias is not None:
                    conv.bias.copy_(bias)
            else:
                bn = modules[bn_name]
                bn.weight.fill_(1.0)
                bn.bias.copy_(bias if bias is not None else torch.zeros_like(bn.bias))
                bn.running_mean.zero_()
                bn.running_var.fill_(1.0 - bn.eps)
                batchnorms.append(bn_name)
        seen.add(path)
    deployed = {n for n in pairs if not n.startswith("aux")}
    missing = deployed - seen
    if missing:
        raise ValueError("%s: no weights for %s" % (onnx_path, ", ".join(sorted(missing))))
    return batchnorms


def recalibrate_batchnorms(net, batchnorms, images):
    """Steps 2 and 3 on `images` (N x 3 x H x W, BGR 0-255): keeps eval output exact."""
    modules = dict(net.named_modules())
    sums = {n: [0.0, 0.0, 0] for n in batchnorms}
    hooks = []

    def hook_for(name):
        def pre(_module, inputs):
            z = inputs[0].double()
            s = sums[name]
            s[0] = s[0] + z.mean(dim=(0, 2, 3)) * z.shape[0]
            s[1] = s[1] + (z * z).mean(dim=(0, 2, 3)) * z.shape[0]
            s[2] += z.shape[0]
        return pre

    for n in batchnorms:
        hooks.append(modules[n].register_forward_pre_hook(hook_for(n)))
    was_training = net.training
    net.eval()
    with torch.no_grad():
        for start in range(0, images.shape[0], 8):
            net(normalise(images[start:start + 8]))
    for h in hooks:
        h.remove()
    with torch.no_grad():
        for n in batchnorms:
            bn = modules[n]
            total, squares, count = sums[n]
            mean = total / count
            var = (squares / count - mean * mean).clamp(min=1e-8)
            bias = bn.bias.double().clone()
            bn.running_mean.copy_(mean.float())
            bn.running_var.copy_(var.float())
            bn.weight.copy_(torch.sqrt(var + bn.eps).float())
            bn.bias.copy_((bias + mean).float())
    net.train(was_training)


def read_sidecar(onnx_path):
    """The model's sidecar (MODEL.json beside MODEL.onnx) as a dict; {} when there is none."""
    sidecar_path = os.path.splitext(onnx_path)[0] + ".json"
    if not os.path.exists(sidecar_path):
        return {}
    with open(sidecar_path) as f:
        return json.load(f)


def exported_softmax_at(onnx_path):
    """Where the model's graph takes its softmax (bisenet.SOFTMAX_AT), from its sidecar:
    "input" for the exports from before the sidecar named it."""
    return read_sidecar(onnx_path).get("softmax_at", "input")


def check_against_reference(net, onnx_path, tolerance=1e-4):
    """The largest difference from the export's reference output (MODEL.reference.json)."""
    ref_path = os.path.splitext(onnx_path)[0] + ".reference.json"
    with open(ref_path) as f:
        ref = json.load(f)
    from onnx_export import pattern_input
    deployed = DeployedBiSeNet(net, exported_softmax_at(onnx_path)).eval()
    with torch.no_grad():
        probs = deployed(torch.from_numpy(pattern_input())).numpy()[0]
    worst = 0.0
    for (y, x), expected in zip(ref["pixels"], ref["probabilities"]):
        worst = max(worst, float(np.abs(probs[:, y, x] - np.array(expected)).max()))
    net.train()
    if worst > tolerance:
        raise ValueError("%s: imported network differs from %s by %.2e (tolerance %.0e)" %
                         (onnx_path, ref_path, worst, tolerance))
    return worst


def import_onnx(onnx_path, num_classes, calibration_images, arch="v1"):
    """A BiSeNet of size `arch` with the exported weights, BatchNorms recalibrated; checked
    against the reference output written beside the model. The sidecar (MODEL.json) names the
    model's architecture (v1 when it does not); another `arch` is an error."""
    sidecar = read_sidecar(onnx_path)
    exported = sidecar.get("architecture", "v1")
    if sidecar and exported != arch:
        raise ValueError("%s: architecture %s, not %s" % (onnx_path, exported, arch))
    net = build(arch, num_classes)
    batchnorms = load_onnx_weights(net, onnx_path)
    exact = check_against_reference(net, onnx_path)
    recalibrate_batchnorms(net, batchnorms, calibration_images)
    after = check_against_reference(net, onnx_path)
    return net, {"batchnorms": len(batchnorms), "max_diff_folded": exact, "max_diff_recalibrated": after}
