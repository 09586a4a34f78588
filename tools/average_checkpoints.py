#!/usr/bin/python3
"""Averages the weights of several BiSeNet checkpoints of one lineage into one (a "model
soup", Wortsman et al. 2022), optionally re-estimating its BatchNorm statistics.

  /usr/bin/python3 tools/average_checkpoints.py --out SOUP.pt \
      RUN16/epoch_01.pt RUN20/epoch_01.pt[:WEIGHT] ... \
      [--recalibrate DATA/train4:0:50 DATA/train5:0:50 ...] [--threads 2] [--batch 8]

Why: the fine-tuning runs that start from one checkpoint (runs 17, 20 and 21 from run 16)
trade classes against each other more than they improve, and each restart of the learning
rate moves the network about as far as the differences between runs. Networks fine-tuned
from one parent lie in one basin of the loss, where the average of their weights is often
better than any of them; it costs nothing at inference, unlike an ensemble of their outputs.

Every checkpoint must have the same architecture and classes (the averaged tensors must
match by name and shape; a checkpoint of another lineage would average meaninglessly, which
the tool cannot detect: keep to one parent). WEIGHT (default 1) weighs a checkpoint; the
weights are normalised to sum to one. Integer tensors (BatchNorm's batch counters) are
taken from the first checkpoint.

The running means and variances of the BatchNorms are averaged as well, which is not what
the averaged network would measure. --recalibrate replaces them with the statistics of the
averaged network on those images (train mode, a cumulative average over every batch, no
gradient), as after any change of weights that BatchNorm did not see.

The output has the format of train_bisenet.py's epoch checkpoints (model, classes, arch,
args), so that train_bisenet.py --export-from, --init and seg_diagnostics.py read it; its
"averaged_from" names the inputs (RUN/FILE) and their weights, which onnx_export.py writes
into the sidecar.
"""

import argparse
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bisenet import build, normalise  # noqa: E402
from onnx_export import run_and_file  # noqa: E402
from train_bisenet import ConcatenatedSplits, save_atomically, set_label  # noqa: E402


def parse_input(spec):
    path, sep, weight = spec.rpartition(":")
    if not sep or not weight.replace(".", "", 1).isdigit():
        return spec, 1.0
    return path, float(weight)


def average(inputs):
    """inputs: [(path, weight)]. Returns the first checkpoint with its model averaged."""
    total = sum(w for _, w in inputs)
    if total <= 0:
        raise ValueError("the weights sum to %g; they must sum to more than 0" % total)
    first = None
    summed = None
    for path, weight in inputs:
        ckpt = torch.load(path, map_location="cpu")
        if "model" not in ckpt:
            raise ValueError("%s: not a train_bisenet.py checkpoint (no 'model')" % path)
        if first is None:
            first = ckpt
            summed = {k: v.double() * (weight / total) if v.is_floating_point() else v.clone()
                      for k, v in ckpt["model"].items()}
            continue
        for key in ("arch", "classes"):
            if ckpt.get(key) != first.get(key):
                raise ValueError("%s: %s %s differs from %s's %s" %
                                 (path, key, ckpt.get(key), inputs[0][0], first.get(key)))
        model = ckpt["model"]
        if set(model) != set(summed):
            raise ValueError("%s: its tensors are not those of %s" % (path, inputs[0][0]))
        for k, v in model.items():
            if v.shape != summed[k].shape:
                raise ValueError("%s: %s has shape %s, not %s" % (path, k, tuple(v.shape), tuple(summed[k].shape)))
            if v.is_floating_point():
                summed[k] += v.double() * (weight / total)
    reference = first["model"]
    first["model"] = {k: v.to(reference[k].dtype) for k, v in summed.items()}
    return first


def recalibrate(net, split, batch):
    """Re-estimates every BatchNorm's running statistics on `split` (cumulative average)."""
    norms = [m for m in net.modules() if isinstance(m, torch.nn.modules.batchnorm._BatchNorm)]
    momenta = [m.momentum for m in norms]
    for m in norms:
        m.reset_running_stats()
        m.momentum = None  # cumulative moving average: every batch counts the same
    net.train()
    with torch.no_grad():
        for start in range(0, split.count, batch):
            x, _ = split.batch(list(range(start, min(start + batch, split.count))))
            net(normalise(x))
    for m, momentum in zip(norms, momenta):
        m.momentum = momentum
    net.eval()
    return len(norms)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("checkpoints", nargs="+", help="CHECKPOINT[:WEIGHT], one lineage")
    p.add_argument("--out", required=True)
    p.add_argument("--recalibrate", nargs="+", help="`semex dataset` directories (DIR:START:END)")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--batch", type=int, default=8)
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    inputs = [parse_input(s) for s in args.checkpoints]
    for path, _ in inputs:
        if not os.path.isfile(path):
            sys.exit("%s: no such checkpoint" % path)
    try:
        soup = average(inputs)
    except (ValueError, RuntimeError) as e:
        sys.exit(str(e))
    total = sum(w for _, w in inputs)
    soup["averaged_from"] = [{"checkpoint": run_and_file(path), "weight": w / total} for path, w in inputs]
    for key in ("val", "epoch", "iteration", "train_seconds", "optimizer", "state", "torch_rng"):
        soup.pop(key, None)
    if args.recalibrate:
        split = ConcatenatedSplits(args.recalibrate)
        if split.classes != soup["classes"]:
            sys.exit("%s: classes %s differ from the checkpoints' %s" % (args.recalibrate, split.classes, soup["classes"]))
        net = build(soup.get("arch", "v1"), len(soup["classes"]))
        net.load_state_dict(soup["model"])
        n = recalibrate(net, split, args.batch)
        soup["model"] = net.state_dict()
        soup["recalibrated_on"] = [set_label(s) for s in args.recalibrate]
        print("recalibrated %d BatchNorms on %d images" % (n, split.count), flush=True)
    save_atomically(soup, args.out)
    print("wrote %s: %s" % (args.out, ", ".join("%s x %.3f" % (d["checkpoint"], d["weight"])
                                                   for d in soup["averaged_from"])), flush=True)


if __name__ == "__main__":
    main()
