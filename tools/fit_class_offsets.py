#!/usr/bin/python3
"""Fits one additive offset per class to a BiSeNet checkpoint's logits, the offsets that give
the highest mean mIoU over some rendered sets, and writes the checkpoint with them added to
the main head's last bias.

  /usr/bin/python3 tools/fit_class_offsets.py --checkpoint RUN16/epoch_01.pt --out OFFSET.pt \
      --fit DATA/val_tanker:0:250 DATA/val_trawler:0:250 \
      [--check DATA/val_tanker:250:500 DATA/val_trawler:250:500] [--keep-recall vessel] \
      [--range 1.0] [--threads 2]

Why: the network's class priors are those of its training images, and a dock it has not
seen has other class frequencies and other confusions. Adding b_k to class k's logit
multiplies every pixel's probability of k by exp(b_k) before the normalisation: a change of
prior, the one correction that costs nothing at inference (the head's last 1x1 convolution
has a bias; a constant added to the 1/8 logits passes unchanged through the bilinear
upsampling, so the exported graph computes softmax(z + b) exactly) and leaves the
network's features alone. The map fuses the probabilities frame after frame, so the change
also moves the fused classes; only the validation flights say how (docs/models/training_log.md).

Each --fit set is scored on its own and the objective is the mean of their mIoUs (the model
rule's part 1 averages the two validation docks). The search is deterministic coordinate
descent: each class in turn takes the best value on a grid of step 0.1 within +-range of the
others fixed, sweeps repeat until none improves, then the same with step 0.02 around the
result; only differences matter, so class 0's offset is subtracted from all at the end.
--keep-recall CLASS admits only offsets under which CLASS's recall (its pixels called CLASS)
falls on no --fit set: the mIoU weighs every class alike and would otherwise buy the rarer
classes with the hull, which the mission maps first.

Scoring is on the deployed order (bisenet.DeployedBiSeNet, softmax_at "quarter") at 1/4 of
the input: each 4 x 4 cell's prediction is the argmax of the 1/4 logits plus the offsets,
counted against every label in the cell. The probabilities upsampled to the input differ
from that only within about 4 pixels of a change of class; `semex eval-seg` on the export
gives the full-resolution scores (the training log reports both).

--check sets are scored with the fitted offsets and without, never used to fit: the gain
there is the honest estimate. The output has the format of train_bisenet.py's checkpoints,
with "class_logit_offsets" (class -> offset), "offsets_fitted_on" and, with --keep-recall,
"offsets_keep_recall_of", which onnx_export.py writes into the sidecar.
"""

import argparse
import os
import sys

import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bisenet import build, normalise  # noqa: E402
from train_bisenet import RenderedSplit, save_atomically, scores, set_label  # noqa: E402

CELL = 4  # the deployed softmax's resolution: 1/4 of the input


class QuarterScores:
    """One set's 1/4-resolution logits and per-cell label counts, scored for any offsets."""

    def __init__(self, net, spec, batch):
        split = RenderedSplit(spec)
        self.name = spec
        self.classes = split.classes
        k = len(self.classes)
        h, w = split.h // CELL, split.w // CELL
        logits, counts = [], []
        with torch.no_grad():
            for start in range(0, split.count, batch):
                x, y = split.batch(list(range(start, min(start + batch, split.count))))
                z8 = net(normalise(x), at_eighth=True)
                logits.append(F.interpolate(z8, size=(h, w), mode="bilinear", align_corners=False))
                one_hot = F.one_hot(y, k).permute(0, 3, 1, 2).float()
                counts.append(F.avg_pool2d(one_hot, CELL) * (CELL * CELL))
        self.logits = torch.cat(logits)  # N x K x h x w
        self.counts = torch.cat(counts)  # N x K x h x w: labels of each class in each cell

    def confusion(self, offsets):
        k = len(self.classes)
        pred = (self.logits + offsets.view(1, k, 1, 1)).argmax(1).flatten()
        cm = torch.zeros(k, k, dtype=torch.float64)
        for t in range(k):
            cm[t] = torch.bincount(pred, weights=self.counts[:, t].flatten().double(), minlength=k)
        return cm


def miou(cm):
    return scores(cm)["miou"]


def recall(cm, c):
    return float(cm[c, c] / cm[c].sum().clamp(min=1))


def mean_miou(cms):
    return sum(miou(cm) for cm in cms) / len(cms)


def confusions(sets, offsets):
    return [s.confusion(offsets) for s in sets]


def coordinate_descent(sets, center, limit, step, admissible):
    """Best admissible offsets on the grid center +- limit (step), one class at a time, every
    class in turn (under a --keep-recall constraint, lowering one class alone can be the only
    admissible move), returned with class 0's offset subtracted from all. `admissible` reads
    the sets' confusion matrices."""
    best = center.clone()
    best_score = mean_miou(confusions(sets, best))
    grid = torch.arange(-limit, limit + 1e-9, step, dtype=torch.float64)
    improved = True
    while improved:
        improved = False
        for c in range(len(center)):
            for value in center[c] + grid:
                trial = best.clone()
                trial[c] = float(value)
                cms = confusions(sets, trial)
                score = mean_miou(cms)
                if score > best_score + 1e-9 and admissible(cms):
                    best, best_score, improved = trial, score, True
    return best - best[0], best_score


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--checkpoint", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--fit", nargs="+", required=True, help="`semex dataset` directories (DIR:START:END)")
    p.add_argument("--check", nargs="*", default=[], help="held-out sets, scored only")
    p.add_argument("--range", type=float, default=1.0, help="largest offset tried, either sign")
    p.add_argument("--keep-recall", help="a class whose recall on no --fit set may fall below "
                   "the checkpoint's own (the class the mission maps first)")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--batch", type=int, default=8)
    args = p.parse_args()
    if not 0 < args.range <= 5:
        sys.exit("--range %g: must be in (0, 5]" % args.range)
    torch.set_num_threads(args.threads)
    if not os.path.isfile(args.checkpoint):
        sys.exit("%s: no such checkpoint" % args.checkpoint)
    ckpt = torch.load(args.checkpoint, map_location="cpu")
    if "model" not in ckpt:
        sys.exit("%s: not a train_bisenet.py checkpoint (no 'model')" % args.checkpoint)
    if ckpt.get("class_logit_offsets"):
        sys.exit("%s: already has class offsets; fit them on the checkpoint without" % args.checkpoint)
    classes = ckpt["classes"]
    k = len(classes)
    if args.keep_recall is not None and args.keep_recall not in classes:
        sys.exit("--keep-recall %s: not one of the classes %s" % (args.keep_recall, classes))
    net = build(ckpt.get("arch", "v1"), k)
    net.load_state_dict(ckpt["model"])
    net.eval()

    def load(spec):
        s = QuarterScores(net, spec, args.batch)
        if s.classes != classes:
            sys.exit("%s: classes %s differ from the checkpoint's %s" % (spec, s.classes, classes))
        return s

    fit = [load(s) for s in args.fit]
    check = [load(s) for s in args.check]
    zero = torch.zeros(k, dtype=torch.float64)
    if args.keep_recall is None:
        def admissible(_):
            return True
    else:
        kept = classes.index(args.keep_recall)
        floors = [recall(cm, kept) for cm in confusions(fit, zero)]

        def admissible(cms):
            return all(recall(cm, kept) >= f - 1e-12 for cm, f in zip(cms, floors))
    coarse, _ = coordinate_descent(fit, zero, args.range, 0.1, admissible)
    offsets, score = coordinate_descent(fit, coarse, 0.1, 0.02, admissible)

    def report(label, sets):
        before, after = confusions(sets, zero), confusions(sets, offsets)
        for s, cm0, cm1 in zip(sets, before, after):
            print("%s %s: mIoU %.4f -> %.4f" % (label, s.name, miou(cm0), miou(cm1)), flush=True)
            if args.keep_recall is not None:
                print("  %s recall %.4f -> %.4f" % (args.keep_recall, recall(cm0, kept), recall(cm1, kept)),
                      flush=True)
        if sets:
            print("%s mean: %.4f -> %.4f" % (label, mean_miou(before), mean_miou(after)), flush=True)

    print("offsets: %s" % ", ".join("%s %+.2f" % (c, float(b)) for c, b in zip(classes, offsets)), flush=True)
    report("fit", fit)
    report("check", check)
    bias = ckpt["model"]["head.1.bias"]
    ckpt["model"]["head.1.bias"] = bias + offsets.to(bias.dtype)
    ckpt["class_logit_offsets"] = {c: round(float(b), 4) for c, b in zip(classes, offsets)}
    if args.keep_recall is not None:
        ckpt["offsets_keep_recall_of"] = args.keep_recall
    ckpt["offsets_fitted_on"] = [set_label(s) for s in args.fit]
    # Not a point to resume training from, and its training-time validation scores were
    # measured without the offsets.
    for key in ("val", "optimizer", "state", "torch_rng"):
        ckpt.pop(key, None)
    save_atomically(ckpt, args.out)
    print("wrote %s (fit mean mIoU at 1/4: %.4f)" % (args.out, score), flush=True)


if __name__ == "__main__":
    main()
