"""Exports a trained BiSeNet checkpoint to the ONNX model the C++ side runs with OpenCV DNN.

Writes three files:
  MODEL.onnx             opset 13, input "bgr" 1x3x288x512 raw BGR 0-255, output
                         "probabilities" 1xKx288x512 (softmax over classes, taken at 1/4
                         and upsampled: bisenet.SOFTMAX_AT; the context path's upsampled
                         refinements as deconvolutions: bisenet.REFINE_UPSAMPLING), fp32
                         weights;
  MODEL.json             the sidecar the C++ OnnxSegmenter checks: classes, input shape,
                         normalisation, and where the weights came from;
  MODEL.reference.json   PyTorch's output on a fixed pattern input at sampled pixels, which
                         the C++ test compares with OpenCV's output.

OpenCV 4.6 traps handled here: torch 1.13 emits Identity nodes for weight
tensors used twice, which OpenCV cannot import, so each is replaced by a copy of the tensor
under the Identity's output name; softmax is exported at opset 13, where it is a single node
over axis 1 (below 13 it becomes transposes that cost ~10 ms); weights stay fp32 (fp16 and
DequantizeLinear weights do not load).

--weights int8 stores each Conv's weights as int8 instead (a quarter of the bytes; the two
refinement deconvolutions keep fp32, int8_weights.store_weights_as_int8 says why),
which OpenCV 4.6 does load in this form: an INT8 initializer q, a Cast to float (folded at
import), the Conv with q and the bias divided by the scale, then a Mul by
the per-output-channel scale s (q = round(W / s), s = max |W| / 127 over the channel). The
network is quantized in PyTorch first (every BatchNorm folded into its conv, the weights
rounded to their grid), so the reference output is the int8 network's and the C++ test
holds OpenCV to it as tightly as an fp32 export. Computation stays fp32. The shipped
model keeps fp32 weights in the file (docs/models/training_log.md, "Weights
stored as int8").

  python3 tools/onnx_export.py --from-onnx OLD.onnx --out NEW.onnx [--weights int8]
re-exports a shipped model (its checkpoint need not be kept) with today's graph: the weights
are imported exactly (onnx_import.load_onnx_weights, checked against OLD's reference output)
and written again; the sidecar keeps OLD's provenance (checkpoint, epoch, validation).
"""

import json
import os

import numpy as np
import onnx
import torch
from onnx import numpy_helper

from bisenet import BGR_MEAN, BGR_STD, REFINE_UPSAMPLING, SOFTMAX_AT, DeployedBiSeNet, build
from int8_weights import quantize_network_, store_weights_as_int8

INPUT_SHAPE = (1, 3, 288, 512)


def pattern_input():
    """A deterministic input both sides can build: value = (7x + 13y + 71c) mod 256."""
    _, c, h, w = INPUT_SHAPE
    cc, yy, xx = np.meshgrid(np.arange(c), np.arange(h), np.arange(w), indexing="ij")
    return ((7 * xx + 13 * yy + 71 * cc) % 256).astype(np.float32)[None]


def sample_pixels(count=64, seed=7):
    rng = np.random.RandomState(seed)
    return [(int(rng.randint(INPUT_SHAPE[2])), int(rng.randint(INPUT_SHAPE[3]))) for _ in range(count)]


def replace_identities(model):
    """Removes Identity nodes: an Identity of an initializer becomes a copy of that tensor;
    any other Identity is bypassed by renaming its consumers' inputs."""
    graph = model.graph
    before = len(graph.node)
    initializers = {t.name: t for t in graph.initializer}
    rename = {}
    keep = []
    for node in graph.node:
        if node.op_type != "Identity":
            keep.append(node)
            continue
        src, dst = node.input[0], node.output[0]
        if src in initializers:
            copy = onnx.TensorProto()
            copy.CopyFrom(initializers[src])
            copy.name = dst
            graph.initializer.append(copy)
        else:
            rename[dst] = src
    for node in keep:
        for i, name in enumerate(node.input):
            while name in rename:
                name = rename[name]
            node.input[i] = name
    for out in graph.output:
        if out.name in rename:
            raise RuntimeError("graph output %s is an Identity of a non-constant" % out.name)
    del graph.node[:]
    graph.node.extend(keep)
    return before - len(keep)


MAX_MODEL_BYTES = 8_000_000  # the bound on a shipped model file


def export(checkpoint_path, onnx_path):
    ckpt = torch.load(checkpoint_path, map_location="cpu")
    classes = ckpt["classes"]
    arch = ckpt.get("arch", "v1")
    net = build(arch, len(classes))
    net.load_state_dict(ckpt["model"])
    provenance = {
        "source_checkpoint": run_and_file(checkpoint_path),
        "epoch": ckpt.get("epoch", ckpt.get("state", {}).get("epoch")),
        "validation": ckpt.get("val"),
    }
    # Which sets the run trained and was validated on, so that "validation" can be read:
    # runs are validated on different sets (docs/models/training_log.md, "Choosing between runs").
    args = ckpt.get("args") or {}
    if ckpt.get("averaged_from"):
        # An average of checkpoints (average_checkpoints.py): its args are its first input's,
        # so its lineage is the inputs, not that run's training sets.
        provenance["averaged_from"] = ckpt["averaged_from"]
        if ckpt.get("recalibrated_on"):
            provenance["batchnorm_recalibrated_on"] = ckpt["recalibrated_on"]
        args = {k: v for k, v in args.items() if k not in ("train", "init", "val")}
    if args.get("train"):
        provenance["trained_on"] = [os.path.basename(os.path.normpath(d)) for d in args["train"]]
    if args.get("val"):
        provenance["validation_set"] = {"data": os.path.basename(os.path.normpath(args["val"])),
                                        "images": args.get("val_count")}
    if args.get("init"):
        provenance["initialised_from"] = run_and_file(args["init"])
    # fit_class_offsets.py: the offsets are already in the head's bias, recorded for the reader.
    for key in ("class_logit_offsets", "offsets_fitted_on", "offsets_keep_recall_of"):
        if ckpt.get(key):
            provenance[key] = ckpt[key]
    write_model(net, classes, arch, provenance, onnx_path)


def run_and_file(path):
    """RUN/FILE of a checkpoint's path: every run names its checkpoints alike (epoch_01.pt),
    so the file alone does not say which run it came from."""
    path = os.path.normpath(path)
    return os.path.join(os.path.basename(os.path.dirname(path)), os.path.basename(path))


def reexport(old_onnx_path, onnx_path, softmax_at="quarter", refine_upsampling="deconvolution", weights="fp32"):
    """OLD's weights in today's graph (see the module's docstring)."""
    from onnx_import import check_against_reference, exported_softmax_at, load_onnx_weights, read_sidecar
    old = read_sidecar(old_onnx_path)
    if "classes" not in old:
        raise ValueError("%s: no sidecar with its classes beside it" % old_onnx_path)
    net = build(old.get("architecture", "v1"), len(old["classes"]))
    load_onnx_weights(net, old_onnx_path)
    worst = check_against_reference(net, old_onnx_path)
    net.eval()
    provenance = {k: old[k] for k in ("source_checkpoint", "epoch", "validation", "trained_on",
                                      "validation_set", "initialised_from", "averaged_from",
                                      "batchnorm_recalibrated_on", "class_logit_offsets",
                                      "offsets_fitted_on", "offsets_keep_recall_of") if k in old}
    provenance["reexported_from"] = "%s (softmax_at %s, refine_upsampling %s, weights %s; imported to %.1e of its reference)" % (
        os.path.basename(old_onnx_path), exported_softmax_at(old_onnx_path),
        old.get("refine_upsampling", "resize"), old.get("weights", "fp32"), worst)
    write_model(net, old["classes"], old.get("architecture", "v1"), provenance, onnx_path, softmax_at,
                refine_upsampling, weights)


WEIGHTS = ("fp32", "int8")  # how the file stores the convolutions' weights (int8_weights.py)


def write_model(net, classes, arch, provenance, onnx_path, softmax_at="quarter",
                refine_upsampling="deconvolution", weights="fp32"):
    """MODEL.onnx, MODEL.json and MODEL.reference.json of `net` (see the module's docstring).
    weights "int8" rounds `net`'s conv weights to their int8 grid in place."""
    if weights not in WEIGHTS:
        raise ValueError("weights %r: one of %s" % (weights, ", ".join(WEIGHTS)))
    net.eval()
    if weights == "int8":
        # The refinements that become deconvolutions keep fp32 weights (int8_weights.py,
        # store_weights_as_int8).
        quantize_network_(net, skip={"context.refine32.0", "context.refine16.0"}
                          if refine_upsampling == "deconvolution" else ())
    deployed = DeployedBiSeNet(net, softmax_at, refine_upsampling).eval()
    with torch.no_grad():
        probs = deployed(torch.from_numpy(pattern_input())).numpy()[0]
        # The deployed graph must compute the training graph's function (checked before
        # anything is written): the reference is what the C++ test holds OpenCV to.
        training_graph = DeployedBiSeNet(net, softmax_at, "resize").eval()
        gap = float(np.abs(training_graph(torch.from_numpy(pattern_input())).numpy()[0] - probs).max())
    if gap > 1e-5:
        raise RuntimeError("%s: the deployed graph (refine_upsampling %s) differs from the training "
                           "graph by %.2e on the pattern input" % (onnx_path, refine_upsampling, gap))
    dummy = torch.zeros(INPUT_SHAPE)
    tmp = onnx_path + ".partial"
    torch.onnx.export(deployed, dummy, tmp, opset_version=13, input_names=["bgr"],
                      output_names=["probabilities"], do_constant_folding=True)
    model = onnx.load(tmp)
    replaced = replace_identities(model)
    loadable = {onnx.TensorProto.FLOAT, onnx.TensorProto.INT64}
    if weights == "int8":
        store_weights_as_int8(model)
        loadable.add(onnx.TensorProto.INT8)
    for t in model.graph.initializer:
        if t.data_type not in loadable:
            raise RuntimeError("initializer %s has data type %d: only fp32 weights (or int8 ones "
                               "under a Cast) load in OpenCV 4.6" % (t.name, t.data_type))
    initializers = {t.name for t in model.graph.initializer}
    for node in model.graph.node:
        # A Cast of a constant is folded at import; of a computed tensor it is not supported.
        if node.op_type in ("DequantizeLinear", "QuantizeLinear") or (
                node.op_type == "Cast" and node.input[0] not in initializers):
            raise RuntimeError("node %s (%s) would not import into OpenCV 4.6" % (node.name, node.op_type))
    onnx.checker.check_model(model)
    onnx.save(model, tmp)
    if os.path.getsize(tmp) > MAX_MODEL_BYTES:
        size = os.path.getsize(tmp)
        os.remove(tmp)
        raise RuntimeError("%s would be %.1f MB: models/ holds at most %.0f MB" %
                           (onnx_path, size / 1e6, MAX_MODEL_BYTES / 1e6))
    os.replace(tmp, onnx_path)

    base = os.path.splitext(onnx_path)[0]
    pixels = sample_pixels()
    reference = {
        "input": "pattern: value(c, y, x) = (7 x + 13 y + 71 c) mod 256, BGR planes, float",
        "pixels": [[y, x] for y, x in pixels],
        "probabilities": [[float(probs[k, y, x]) for k in range(len(classes))] for y, x in pixels],
        "argmax_histogram": np.bincount(probs.argmax(0).ravel(), minlength=len(classes)).tolist(),
    }
    sidecar = {
        "classes": classes,
        "input": list(INPUT_SHAPE),
        "input_format": "raw BGR 0-255 float (cv::dnn::blobFromImage with scale 1, no mean, no swap)",
        "output": "softmax probabilities, 1 x K x H x W",
        "softmax_at": deployed.softmax_at,
        "refine_upsampling": deployed.refine_upsampling,
        "normalisation": {"mean_bgr": list(BGR_MEAN), "std_bgr": list(BGR_STD), "inside_graph": True},
        "opset": 13,
        "weights": weights,
        **provenance,
        "architecture": arch,
        "parameters": int(sum(p.numel() for p in net.parameters())),
    }
    for path, obj in ((base + ".json", sidecar), (base + ".reference.json", reference)):
        with open(path + ".partial", "w") as f:
            json.dump(obj, f, indent=1)
            f.write("\n")
        os.replace(path + ".partial", path)
    size = os.path.getsize(onnx_path)
    print("wrote %s (%.2f MB, %d Identity nodes replaced; %.1e from the training graph), %s.json, "
          "%s.reference.json" % (onnx_path, size / 1e6, replaced, gap, base, base))


if __name__ == "__main__":
    import argparse
    parser = argparse.ArgumentParser(description="Re-export a shipped model with today's graph.")
    parser.add_argument("--from-onnx", required=True, help="the shipped model (with its .json and .reference.json)")
    parser.add_argument("--out", required=True, help="the model to write (may be the same file)")
    parser.add_argument("--softmax-at", default="quarter", choices=SOFTMAX_AT)
    parser.add_argument("--refine-upsampling", default="deconvolution", choices=REFINE_UPSAMPLING)
    parser.add_argument("--weights", default="fp32", choices=WEIGHTS,
                        help="how the file stores the convolutions' weights (int8: a quarter of the bytes)")
    cli = parser.parse_args()
    reexport(cli.from_onnx, cli.out, cli.softmax_at, cli.refine_upsampling, cli.weights)
