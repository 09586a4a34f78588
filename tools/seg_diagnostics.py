"""Where a trained BiSeNet's errors are: how well it fits the sets it trained on, how far its
errors lie from class boundaries, and what the head's 1/8 resolution alone would cost.

  /usr/bin/python3 tools/seg_diagnostics.py --checkpoint RUN/epoch_01.pt \
      --data DATA/val DATA/train4:0:200 [--threads 2] [--scale 0.5]

For each --data set (a `semex dataset` directory, DIR:START:END for samples START to END-1):
  * mIoU and pixel accuracy of the checkpoint (PyTorch, argmax of the logits at input size;
    the deployed graph's softmax at 1/4 moves mIoU by about 2e-4, docs/models/training_log.md): a training
    set scored as well as a validation set says the network does not over-fit, it fits no
    better;
  * its errors by distance to the nearest pixel of another ground-truth class (chessboard
    distance, bands 0-1, 2-3, 4-7, 8-15 and 16 pixels or more): per class, the error rate in
    the band and the band's share of the class's errors;
  * the resolution ceiling: the ground truth's one-hot labels averaged over 8 x 8 (and 4 x 4)
    cells, upsampled bilinearly as the head's logits are, and scored against itself: what a
    head that is right in every cell would still lose at that resolution.
--scale S scores the network on the images shrunk by S as `train_bisenet.py --scale` trains
(area averaging), its logits upsampled back bilinearly and scored against the full labels.
"""

import argparse
import os
import sys

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bisenet import build, normalise  # noqa: E402
from train_bisenet import RenderedSplit, confusion, scores, shrunk_size  # noqa: E402

BANDS = (0, 2, 4, 8, 16)  # lower edges, pixels; the last band is open


def boundary_distance(labels):
    """Chessboard distance of each pixel to the nearest pixel of another class, capped at
    BANDS[-1] (labels: N x H x W long tensor)."""
    edge = torch.zeros_like(labels, dtype=torch.bool)
    dx = labels[:, :, 1:] != labels[:, :, :-1]
    dy = labels[:, 1:, :] != labels[:, :-1, :]
    edge[:, :, 1:] |= dx
    edge[:, :, :-1] |= dx
    edge[:, 1:, :] |= dy
    edge[:, :-1, :] |= dy
    distance = torch.full(labels.shape, BANDS[-1], dtype=torch.long)
    distance[edge] = 0
    reached = edge.float().unsqueeze(1)
    for r in range(1, BANDS[-1]):
        reached = F.max_pool2d(reached, 3, 1, 1)
        distance[(reached[:, 0] > 0) & (distance > r)] = r
    return distance


def resolution_ceiling(labels, k, cell):
    """Confusion of the cell-averaged, bilinearly upsampled ground truth against itself."""
    h, w = labels.shape[1:]
    onehot = F.one_hot(labels, k).permute(0, 3, 1, 2).float()
    up = F.interpolate(F.avg_pool2d(onehot, cell), size=(h, w), mode="bilinear", align_corners=False)
    return confusion(up.argmax(1), labels, k)


def predict(net, x, scale):
    """Argmax of the network's logits on x, shrunk by `scale` first (1: as given)."""
    if scale == 1.0:
        return net(normalise(x)).argmax(1)
    small = F.interpolate(x, size=shrunk_size(x, scale), mode="area")
    return F.interpolate(net(normalise(small)), size=x.shape[2:], mode="bilinear", align_corners=False).argmax(1)


def diagnose(net, spec, split, batch, scale=1.0):
    k = len(split.classes)
    nb = len(BANDS)
    cm = torch.zeros(k, k, dtype=torch.long)
    ceilings = {cell: torch.zeros(k, k, dtype=torch.long) for cell in (8, 4)}
    wrong = torch.zeros(k, nb, dtype=torch.long)
    total = torch.zeros(k, nb, dtype=torch.long)
    band_of = torch.bucketize(torch.arange(BANDS[-1] + 1), torch.tensor(BANDS[1:]), right=True)
    with torch.no_grad():
        for start in range(0, split.count, batch):
            x, y = split.batch(list(range(start, min(start + batch, split.count))))
            pred = predict(net, x, scale)
            cm += confusion(pred, y, k)
            for cell in ceilings:
                ceilings[cell] += resolution_ceiling(y, k, cell)
            band = band_of[boundary_distance(y)]
            index = (y * nb + band).flatten()
            total += torch.bincount(index, minlength=k * nb).view(k, nb)
            wrong += torch.bincount(index[(pred != y).flatten()], minlength=k * nb).view(k, nb)
    m = scores(cm)
    print("%s%s: %d images, pixel accuracy %.4f, mIoU %.4f, per class %s" %
          (spec, "" if scale == 1.0 else " at scale %g" % scale, split.count, m["overall_acc"], m["miou"],
           " ".join("%s %.3f" % (c, v) for c, v in zip(split.classes, m["per_class_iou"]))))
    for cell, c in ceilings.items():
        mc = scores(c)
        print("  resolution ceiling at 1/%d: pixel accuracy %.4f, mIoU %.4f (%s)" %
              (cell, mc["overall_acc"], mc["miou"], " ".join("%.3f" % v for v in mc["per_class_iou"])))
    names = ["%d-%d px" % (a, b - 1) for a, b in zip(BANDS, BANDS[1:])] + [">=%d px" % BANDS[-1]]
    print("  errors by distance to a class boundary: error rate in the band / the band's share of the class's errors")
    print("  %-12s %s" % ("", "".join("%16s" % n for n in names)))
    for c in range(k):
        cells = ["%7.1f%% /%5.1f%%" % (100.0 * wrong[c, b] / max(int(total[c, b]), 1),
                                      100.0 * wrong[c, b] / max(int(wrong[c].sum()), 1)) for b in range(nb)]
        print("  %-12s %s" % (split.classes[c], "".join("%16s" % s for s in cells)))
    share = wrong.sum(0).double() / max(int(wrong.sum()), 1)
    print("  %-12s %s" % ("all errors", "".join("%16s" % ("%.1f%%" % (100 * s)) for s in share)), flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--checkpoint", required=True, help="a train_bisenet.py checkpoint (RUN/epoch_NN.pt, best.pt)")
    p.add_argument("--data", nargs="+", required=True, help="`semex dataset` directories (DIR:START:END)")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--batch", type=int, default=8)
    p.add_argument("--scale", type=float, default=1.0, help="shrink the images by this factor first (0 < S <= 1)")
    args = p.parse_args()
    if not 0.0 < args.scale <= 1.0:
        p.error("--scale must be in (0, 1], not %g" % args.scale)
    torch.set_num_threads(args.threads)
    ckpt = torch.load(args.checkpoint)
    splits = [RenderedSplit(spec) for spec in args.data]
    classes = splits[0].classes
    for spec, split in zip(args.data, splits):
        if ckpt.get("classes", classes) != split.classes:
            sys.exit("%s: classes %s, %s's are %s" % (args.checkpoint, ckpt.get("classes"), spec, split.classes))
    net = build(ckpt.get("arch", "v1"), len(classes))
    net.load_state_dict(ckpt["model"])
    net.eval()
    for spec, split in zip(args.data, splits):
        diagnose(net, spec, split, args.batch, args.scale)


if __name__ == "__main__":
    main()
