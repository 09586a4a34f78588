#!/usr/bin/python3
"""Trains our BiSeNet on datasets rendered by `semex dataset` and exports it to ONNX.

  /usr/bin/python3 tools/train_bisenet.py --train DATA/train [DATA/train2 ...] --val DATA/val \
      --out RUN [--epochs 12] [--batch 8] [--lr 0.004] [--threads 2] [--seed 0] [--resume] \
      [--init OTHER_RUN/best.pt | --init models/bisenet_shipyard.onnx] [--augment] \
      [--crop-width 256] [--scale 0.5] [--zoom 1.6 [--zoom-probability 0.5]] [--aux-warmup 300] \
      [--arch v1|deep|deeper|deepest|deepest_shared] [--keep-epochs] [--ohem 0.7] \
      [--teacher OTHER_RUN/epoch_01.pt [--distill 3] [--distill-temperature 2]] [--only spatial]
  /usr/bin/python3 tools/train_bisenet.py --export models/bisenet_shipyard.onnx --out RUN \
      [--export-from epoch_07.pt]

Training is seeded and resumable: RUN/checkpoint.pt (model, optimiser, schedule, RNG state,
position in the epoch) is replaced atomically every --checkpoint-every iterations and at
each epoch's end, so --resume after a kill continues where the last checkpoint stood.
RUN/train_log.csv has one line per logged iteration, RUN/val_log.csv one per epoch
(pixel accuracy, mean IoU on --val-count validation images); RUN/best.pt is the epoch with the
best validation mIoU, which --export writes out (--export-from another checkpoint of RUN;
--keep-epochs also keeps each epoch's as RUN/epoch_NN.pt). Several --train directories are
trained on as one set; DIR:START:END takes samples START to END-1 of one. --init starts from
another run's weights (a fresh optimiser and schedule: fine-tuning on new data), or from an
exported model's weights (MODEL.onnx, see onnx_import.py: the checkpoint of a shipped model
need not be kept). --augment adds photometric augmentation on top of the renderer's domain
randomisation (channel permutations, grey, haze veils, gain and contrast), drawn from (seed,
epoch, position) so that a resumed epoch sees the same images; --crop-width
trains on a random window of each image (drawn the same way), at full scale; --scale S trains
on the images shrunk by S (area averaging; labels by nearest neighbour), for more images per
second (0.5: 3.4 times, 0.29 against 0.98 s per batch of 8 for `deepest` on two cores), the
validation stays at full scale; --aux-warmup N
trains only the auxiliary heads for the first N iterations (for an --init without them);
--ohem P keeps only the pixels whose true class has a probability below P in every head's
loss (at least a sixteenth of them: online hard example mining, as BiSeNet trains).
--arch picks the network's size (bisenet.ARCHITECTURES); it is kept in the checkpoints and
the exported sidecar: --resume refuses one of another size, --init accepts a smaller one
only where the larger adds backbone blocks (they start as the identity, bisenet.grow_from),
and a network with its own spatial path for a "_shared" one whose spatial path reads the
stem (bisenet.share_stem_from); --export builds the checkpoint's.
--teacher distils from a trained checkpoint (knowledge distillation): --distill times the
per-pixel KL divergence from the teacher's class distribution to the main head's, both at
--distill-temperature (times its square), is added to the labels' loss. --only PREFIX ...
trains only the parameters whose names start with one of the prefixes (a part made new
learns beside the trained rest, whose BatchNorm statistics still follow the images).

Export (see onnx_export.py): opset 13, input 1x3x288x512 raw BGR 0-255, normalisation and
softmax inside the graph, fp32 weights, Identity nodes on shared weights replaced by copies,
checked with onnx.checker; a reference output on a fixed pattern input is written beside
the model for the C++ test that compares OpenCV's output with PyTorch's.
"""

import argparse
import csv
import json
import os
import random
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bisenet import ARCHITECTURES, build, grow_from, normalise, share_stem_from  # noqa: E402


def split_range(spec):
    """'DIR' -> (DIR, None); 'DIR:START:END' -> (DIR, (START, END)): samples START to END-1."""
    parts = spec.rsplit(":", 2)
    if len(parts) == 3 and parts[1].isdigit() and parts[2].isdigit():
        return parts[0], (int(parts[1]), int(parts[2]))
    return spec, None


def set_label(spec):
    """'PATH/DIR:START:END' -> 'DIR:START:END': how a checkpoint names the sets it was made
    from (the machine's paths say nothing to a reader of the sidecar)."""
    directory, window = split_range(spec)
    name = os.path.basename(os.path.normpath(directory))
    return name if window is None else "%s:%d:%d" % (name, window[0], window[1])


class RenderedSplit:
    """A `semex dataset` directory, memory-mapped (dataset.json, rgb.u8, labels.u8); as
    DIR:START:END only its samples START to END-1 (a render's samples depend only on the seed
    and their index, so these are the images `--count END` renders after the first START)."""

    def __init__(self, spec):
        directory, window = split_range(spec)
        with open(os.path.join(directory, "dataset.json")) as f:
            info = json.load(f)
        self.h, self.w = info["height"], info["width"]
        self.classes = info["classes"]
        start, end = window if window else (0, info["count"])
        if not 0 <= start < end <= info["count"]:
            sys.exit("%s: samples %d to %d asked, the set has %d" % (spec, start, end, info["count"]))
        self.count = end - start
        pixels = self.h * self.w
        # As SegmentationDataset in C++: the arrays must be exactly what dataset.json says.
        for name, per_pixel in (("rgb.u8", 3), ("labels.u8", 1)):
            size = os.path.getsize(os.path.join(directory, name))
            if size != info["count"] * pixels * per_pixel:
                sys.exit("%s: %d bytes, dataset.json implies %d (truncated or mismatched)"
                         % (os.path.join(directory, name), size, info["count"] * pixels * per_pixel))
        self.directory, self.start = directory, start
        self.rgb = np.memmap(os.path.join(directory, "rgb.u8"), np.uint8, "r", offset=start * pixels * 3,
                             shape=(self.count, self.h, self.w, 3))
        self.labels = np.memmap(os.path.join(directory, "labels.u8"), np.uint8, "r", offset=start * pixels,
                                shape=(self.count, self.h, self.w))
        # A whole set's class pixels are in dataset.json; a window's are counted when first asked.
        self._class_pixels = None if window else np.array(info["class_pixels"], dtype=np.float64)

    @property
    def class_pixels(self):
        """Pixels of each class over the samples used (the training loss's class weights)."""
        if self._class_pixels is None:
            counts = np.zeros(len(self.classes), dtype=np.float64)
            for i in range(0, self.count, 100):
                counts += np.bincount(self.labels[i:i + 100].reshape(-1), minlength=len(self.classes))
            self._class_pixels = counts
        return self._class_pixels

    def batch(self, indices, flips=None):
        x = torch.from_numpy(np.ascontiguousarray(self.rgb[indices])).permute(0, 3, 1, 2).float()
        y = torch.from_numpy(np.ascontiguousarray(self.labels[indices])).long()
        if y.numel() and int(y.max()) >= len(self.classes):
            # The loss would stop with "Target 200 is out of bounds", naming no file or sample.
            bad = next(int(i) for i in np.atleast_1d(indices) if self.labels[i].max() >= len(self.classes))
            sys.exit("%s: sample %d holds label %d, not a class id (the set has %d classes)"
                     % (os.path.join(self.directory, "labels.u8"), self.start + bad,
                        int(self.labels[bad].max()), len(self.classes)))
        if flips is not None:
            for i, flip in enumerate(flips):
                if flip:
                    x[i] = x[i].flip(-1)
                    y[i] = y[i].flip(-1)
        return x, y


class ConcatenatedSplits:
    """Several rendered splits with the same classes and image size, indexed as one."""

    def __init__(self, directories):
        self.parts = [RenderedSplit(d) for d in directories]
        first = self.parts[0]
        for d, part in zip(directories, self.parts):
            if part.classes != first.classes or (part.h, part.w) != (first.h, first.w):
                sys.exit("%s: classes or image size differ from %s" % (d, directories[0]))
        self.classes, self.h, self.w = first.classes, first.h, first.w
        self.count = sum(part.count for part in self.parts)
        self.class_pixels = sum(part.class_pixels for part in self.parts)
        self.starts = np.cumsum([0] + [part.count for part in self.parts])

    def batch(self, indices, flips=None):
        xs, ys = [], []
        for n, i in enumerate(indices):
            part = int(np.searchsorted(self.starts, i, side="right")) - 1
            x, y = self.parts[part].batch([i - int(self.starts[part])],
                                          None if flips is None else [flips[n]])
            xs.append(x)
            ys.append(y)
        return torch.cat(xs), torch.cat(ys)


def shrunk_size(x, scale):
    """(H, W) of the batch x (N x C x H x W) shrunk by `scale` (--scale), at least 8 x 8."""
    return max(8, round(x.shape[2] * scale)), max(8, round(x.shape[3] * scale))


def segmentation_loss(logits, y, weights, ohem=0.0):
    """Class-weighted cross-entropy over the pixels; with --ohem P (0 < P < 1) only over the hard
    ones (BiSeNet's online hard example mining): those whose true class has a probability below
    P, and at least the sixteenth of the pixels with the largest loss when fewer are. The mean is
    weighted as F.cross_entropy's (the kept pixels' class weights), so P near 1 is the plain loss."""
    if not ohem:
        return F.cross_entropy(logits, y, weight=weights)
    per_pixel = F.cross_entropy(logits, y, reduction="none").reshape(-1)
    w = weights[y].reshape(-1)
    hard = per_pixel > -np.log(ohem)
    fewest = max(1, per_pixel.numel() // 16)
    if int(hard.sum()) < fewest:
        hard = torch.zeros_like(hard)
        hard[torch.topk(per_pixel.detach(), fewest).indices] = True
    return (per_pixel[hard] * w[hard]).sum() / w[hard].sum()


def distillation_loss(logits, teacher_logits, temperature):
    """Knowledge distillation (Hinton et al. 2015) per pixel: the KL divergence from the
    teacher's class distribution to the student's, both softened by the temperature, times
    its square (so the gradients keep their scale), averaged over the pixels."""
    t = temperature
    log_student = F.log_softmax(logits / t, dim=1)
    teacher = F.softmax(teacher_logits / t, dim=1)
    kl = (teacher * (torch.log(teacher.clamp(min=1e-12)) - log_student)).sum(1)
    return kl.mean() * t * t


def load_teacher(path, classes):
    """A trained checkpoint in eval mode, its weights frozen: the network a student imitates."""
    ckpt = torch.load(path)
    if ckpt.get("classes", classes) != classes:
        sys.exit("%s: classes %s differ from the training set's %s" % (path, ckpt.get("classes"), classes))
    teacher = build(ckpt.get("arch", "v1"), len(classes))
    teacher.load_state_dict(ckpt["model"])
    teacher.eval()
    for q in teacher.parameters():
        q.requires_grad_(False)
    print("distilling from %s (%s)" % (path, ckpt.get("arch", "v1")), flush=True)
    return teacher


def photometric(x, rng):
    """Augments one BGR 0-255 image (3 x H x W float tensor) in place of the renderer's
    limits: its colours, haze and contrast, never its geometry (labels stay true)."""
    if rng.random() < 0.25:  # another channel order: colours the renderer never drew
        x = x[torch.tensor(rng.sample(range(3), 3))]
    if rng.random() < 0.1:  # grey
        x = x.mean(0, keepdim=True).expand(3, -1, -1).clone()
    if rng.random() < 0.3:  # a uniform veil of haze or glare in some light colour
        veil = torch.tensor([rng.uniform(120.0, 255.0) for _ in range(3)]).view(3, 1, 1)
        a = rng.uniform(0.1, 0.5)
        x = x * (1.0 - a) + veil * a
    gain, contrast = rng.uniform(0.75, 1.25), rng.uniform(0.7, 1.2)
    mean = x.mean()
    x = (x - mean) * contrast + mean * gain
    return x.clamp(0.0, 255.0)


def zoom_in(x, y, scale, rng):
    """One image (3 x H x W float) and its labels (H x W long) enlarged by `scale` >= 1
    (bilinear for the image, nearest for the labels) and cut back to H x W at a random
    window drawn from rng: the scene as a camera closer to it, or with a longer lens, would
    see it. A flight is made of close views that random poses rarely give (docs/models/training_log.md,
    "Runs 12a, 14, 15, 16 and 17"); this makes more of them from every image."""
    h, w = x.shape[1:]
    zh, zw = max(h, round(h * scale)), max(w, round(w * scale))
    if (zh, zw) == (h, w):
        return x, y
    big = F.interpolate(x[None], size=(zh, zw), mode="bilinear", align_corners=False)[0]
    labels = F.interpolate(y[None, None].float(), size=(zh, zw), mode="nearest")[0, 0].long()
    y0, x0 = rng.randrange(0, zh - h + 1), rng.randrange(0, zw - w + 1)
    return big[:, y0:y0 + h, x0:x0 + w].contiguous(), labels[y0:y0 + h, x0:x0 + w].contiguous()


def confusion(pred, target, k):
    return torch.bincount(target.flatten() * k + pred.flatten(), minlength=k * k).reshape(k, k)


def scores(cm):
    cm = cm.double()
    tp = cm.diag()
    iou = tp / (cm.sum(0) + cm.sum(1) - tp).clamp(min=1)
    return {
        "overall_acc": float(tp.sum() / cm.sum().clamp(min=1)),
        "mean_acc": float((tp / cm.sum(1).clamp(min=1)).mean()),
        "miou": float(iou.mean()),
        "per_class_iou": [float(v) for v in iou],
    }


def evaluate(net, split, count, batch):
    net.eval()
    k = len(split.classes)
    cm = torch.zeros(k, k, dtype=torch.long)
    with torch.no_grad():
        for start in range(0, min(count, split.count), batch):
            idx = list(range(start, min(start + batch, count, split.count)))
            x, y = split.batch(idx)
            cm += confusion(net(normalise(x)).argmax(1), y, k)
    net.train()
    return scores(cm)


def save_atomically(obj, path):
    tmp = path + ".partial"
    torch.save(obj, tmp)
    os.replace(tmp, path)


def append_csv(path, header, row):
    new = not os.path.exists(path)
    with open(path, "a", newline="") as f:
        w = csv.writer(f)
        if new:
            w.writerow(header)
        w.writerow(row)


def train(args):
    torch.set_num_threads(args.threads)
    os.makedirs(args.out, exist_ok=True)
    train_split, val_split = ConcatenatedSplits(args.train), RenderedSplit(args.val)
    k = len(train_split.classes)
    if val_split.classes != train_split.classes:
        sys.exit("train and val have different classes: %s vs %s" % (train_split.classes, val_split.classes))
    # Median-frequency class weights, softened (square root) so rare classes count without
    # swamping the common ones.
    freq = train_split.class_pixels / max(train_split.class_pixels.sum(), 1.0)
    weights = np.sqrt(np.median(freq[freq > 0]) / np.maximum(freq, 1e-6))
    weights = torch.tensor(np.clip(weights, 0.2, 5.0), dtype=torch.float32)

    torch.manual_seed(args.seed)
    net = build(args.arch, k)
    # --only PREFIX: the other weights stay as they are (a part made new, such as the shared
    # spatial path, first learns alone beside the trained rest); their BatchNorm statistics
    # still follow the training images.
    only = tuple(args.only or ())
    trained = []
    for name, q in net.named_parameters():
        q.requires_grad_(not only or name.startswith(only))
        if q.requires_grad:
            trained.append(q)
    if not trained:
        sys.exit("--only %s: no parameter of --arch %s has that name" % (" ".join(args.only), args.arch))
    opt = torch.optim.AdamW(trained, lr=args.lr, weight_decay=1e-4)
    iters_per_epoch = train_split.count // args.batch
    total_iters = iters_per_epoch * args.epochs
    state = {"epoch": 0, "iteration": 0, "best_miou": -1.0, "seconds": 0.0}
    ckpt_path = os.path.join(args.out, "checkpoint.pt")
    resuming = args.resume and os.path.exists(ckpt_path)
    if args.init and not resuming and args.init.endswith(".onnx"):
        # A shipped model without its checkpoint: its weights, BatchNorms recalibrated on the
        # first training images (onnx_import.py).
        from onnx_import import import_onnx
        calibration, _ = train_split.batch(list(range(min(64, train_split.count))))
        imported, report = import_onnx(args.init, k, calibration, args.arch)
        net.load_state_dict(imported.state_dict())
        print("initialised from %s (%d BatchNorms recalibrated on %d images; output against "
              "its reference: %.1e folded, %.1e recalibrated)" %
              (args.init, report["batchnorms"], calibration.shape[0], report["max_diff_folded"],
               report["max_diff_recalibrated"]), flush=True)
    elif args.init and not resuming:
        init = torch.load(args.init)
        if init.get("classes", train_split.classes) != train_split.classes:
            sys.exit("%s: classes %s differ from the training set's %s" %
                     (args.init, init.get("classes"), train_split.classes))
        if init.get("arch", "v1") == args.arch:
            net.load_state_dict(init["model"])
            print("initialised from %s" % args.init, flush=True)
        elif net.spatial_from_stem and not ARCHITECTURES.get(init.get("arch", "v1"), {}).get("spatial_from_stem"):
            try:  # the same network, its spatial path's first two layers replaced by the stem
                dropped = share_stem_from(net, init["model"])
            except ValueError as e:
                sys.exit("%s: architecture %s cannot become --arch %s: %s" %
                         (args.init, init.get("arch", "v1"), args.arch, e))
            print("initialised from %s (%s), its spatial path reading the stem (%d tensors dropped)" %
                  (args.init, init.get("arch", "v1"), len(dropped)), flush=True)
        else:  # a smaller network grown by backbone blocks that start as the identity
            try:
                added = grow_from(net, init["model"])
            except ValueError as e:
                sys.exit("%s: architecture %s cannot grow into --arch %s: %s" %
                         (args.init, init.get("arch", "v1"), args.arch, e))
            print("initialised from %s (%s), grown by %s" % (args.init, init.get("arch", "v1"), ", ".join(added)),
                  flush=True)
    if resuming:
        ckpt = torch.load(ckpt_path)
        if ckpt.get("arch", "v1") != args.arch:
            sys.exit("%s: architecture %s, not --arch %s" % (ckpt_path, ckpt.get("arch", "v1"), args.arch))
        net.load_state_dict(ckpt["model"])
        opt.load_state_dict(ckpt["optimizer"])
        state = ckpt["state"]
        torch.set_rng_state(ckpt["torch_rng"])
        print("resumed at epoch %d iteration %d" % (state["epoch"], state["iteration"]), flush=True)
    net.train()
    teacher = load_teacher(args.teacher, train_split.classes) if args.teacher else None

    def lr_at(it):  # linear warm-up, then poly decay (BiSeNet's schedule)
        if it < args.aux_warmup:
            return args.lr
        it -= args.aux_warmup
        warm = min(1.0, (it + 1) / 200.0)
        return args.lr * warm * (1.0 - it / max(total_iters - args.aux_warmup, 1)) ** 0.9

    def checkpoint():
        save_atomically({"model": net.state_dict(), "optimizer": opt.state_dict(), "state": state,
                         "torch_rng": torch.get_rng_state(), "classes": train_split.classes,
                         "arch": args.arch, "args": vars(args)}, ckpt_path)

    while state["epoch"] < args.epochs:
        # The epoch's order depends only on (seed, epoch), so a resumed epoch sees the same
        # order and skips what it already trained.
        rng = random.Random(args.seed * 1000 + state["epoch"])
        order = list(range(train_split.count))
        rng.shuffle(order)
        flips = [rng.random() < 0.5 for _ in order]
        first = state["iteration"] - state["epoch"] * iters_per_epoch

        def selection(b):  # the batch's positions in the epoch, in file order (fewer seeks)
            return sorted(range(b * args.batch, (b + 1) * args.batch), key=lambda i: order[i])

        def load(b):
            sel = selection(b)
            return train_split.batch([order[i] for i in sel], [flips[i] for i in sel])

        # The next batch is read while this one trains: the twelve docks (21 GB) outgrow the
        # page cache, and a batch read from disk took 0.2 s, half of a half-scale iteration.
        reader = ThreadPoolExecutor(max_workers=1)
        upcoming = reader.submit(load, first) if first < iters_per_epoch else None
        for b in range(first, iters_per_epoch):
            t0 = time.time()
            sel = selection(b)
            x, y = upcoming.result()
            upcoming = reader.submit(load, b + 1) if b + 1 < iters_per_epoch else None
            if args.augment:
                for n, i in enumerate(sel):
                    x[n] = photometric(x[n], random.Random((args.seed * 1000 + state["epoch"]) * 100003 + i))
            if args.zoom > 1.0:
                for n, i in enumerate(sel):
                    r = random.Random((args.seed * 1000 + state["epoch"]) * 100043 + i)
                    if r.random() < args.zoom_probability:
                        x[n], y[n] = zoom_in(x[n], y[n], r.uniform(1.0, args.zoom), r)
            if 0 < args.crop_width < x.shape[3]:
                # One random window per image, at full scale: the network sees more images per
                # second, at the size of objects it will see at 512 x 288.
                xs, ys = [], []
                for n, i in enumerate(sel):
                    r = random.Random((args.seed * 1000 + state["epoch"]) * 100019 + i)
                    x0 = r.randrange(0, x.shape[3] - args.crop_width + 1)
                    xs.append(x[n:n + 1, :, :, x0:x0 + args.crop_width])
                    ys.append(y[n:n + 1, :, x0:x0 + args.crop_width])
                x, y = torch.cat(xs), torch.cat(ys)
            if args.scale != 1.0:
                # Smaller images: the same scenes and context for a quarter of the work at 0.5.
                # Objects look smaller than at 512 x 288; an epoch at 0.5 cost 0.09 of full-scale
                # mIoU (run 12a, docs/models/training_log.md), so a run at full scale must follow.
                size = shrunk_size(x, args.scale)
                x = F.interpolate(x, size=size, mode="area")
                y = F.interpolate(y[:, None].float(), size=size, mode="nearest")[:, 0].long()
            for g in opt.param_groups:
                g["lr"] = lr_at(state["iteration"])
            # Auxiliary warm-up (--aux-warmup): heads that start from scratch beside trained
            # features (an --init from an exported model, which has none) first learn alone,
            # so that their large early gradients do not scramble the features.
            warming = state["iteration"] < args.aux_warmup
            net.detach_aux = warming
            logits, aux16, aux32 = net(normalise(x))
            loss_main = segmentation_loss(logits, y, weights, args.ohem)
            loss_aux = segmentation_loss(aux16, y, weights, args.ohem) + segmentation_loss(aux32, y, weights, args.ohem)
            loss = loss_aux if warming else loss_main + loss_aux
            if teacher is not None and not warming:
                with torch.no_grad():
                    target_logits = teacher(normalise(x))
                loss = loss + args.distill * distillation_loss(logits, target_logits, args.distill_temperature)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()  # parameters without a gradient (the warm-up's frozen ones) stay put
            state["iteration"] += 1
            state["seconds"] += time.time() - t0
            if state["iteration"] % 10 == 0:
                append_csv(os.path.join(args.out, "train_log.csv"),
                           ["iteration", "epoch", "lr", "loss", "loss_main", "train_seconds"],
                           [state["iteration"], state["epoch"], "%.6f" % lr_at(state["iteration"]),
                            "%.4f" % loss.item(), "%.4f" % loss_main.item(), "%.1f" % state["seconds"]])
                print("it %d/%d epoch %d loss %.4f (main %.4f) %.2f s/it" %
                      (state["iteration"], total_iters, state["epoch"], loss.item(), loss_main.item(),
                       time.time() - t0), flush=True)
            if state["iteration"] % args.checkpoint_every == 0:
                checkpoint()
        reader.shutdown()
        state["epoch"] += 1
        m = evaluate(net, val_split, args.val_count, args.batch)
        append_csv(os.path.join(args.out, "val_log.csv"),
                   ["epoch", "iteration", "overall_acc", "mean_acc", "miou"] + ["iou_" + c for c in train_split.classes],
                   [state["epoch"], state["iteration"], "%.4f" % m["overall_acc"], "%.4f" % m["mean_acc"],
                    "%.4f" % m["miou"]] + ["%.4f" % v for v in m["per_class_iou"]])
        print("epoch %d val: acc %.4f mIoU %.4f %s" % (state["epoch"], m["overall_acc"], m["miou"],
                                                     ["%.3f" % v for v in m["per_class_iou"]]), flush=True)
        weights_now = {"model": net.state_dict(), "classes": train_split.classes, "val": m,
                       "arch": args.arch, "epoch": state["epoch"], "iteration": state["iteration"],
                       "train_seconds": state["seconds"], "args": vars(args)}
        if m["miou"] > state["best_miou"]:
            state["best_miou"] = m["miou"]
            save_atomically(weights_now, os.path.join(args.out, "best.pt"))
        if args.keep_epochs:
            # Each epoch's weights, so that the epoch can be chosen afterwards on another
            # validation set (`--export-from epoch_NN.pt`, `semex eval-seg`).
            save_atomically(weights_now, os.path.join(args.out, "epoch_%02d.pt" % state["epoch"]))
        checkpoint()
    print("done: %d iterations, %.0f s of training, best val mIoU %.4f" %
          (state["iteration"], state["seconds"], state["best_miou"]), flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--train", nargs="+",
                   help="one or more `semex dataset` directories (DIR:START:END: its samples START to END-1)")
    p.add_argument("--val")
    p.add_argument("--out", required=True, help="run directory: checkpoints and logs")
    p.add_argument("--epochs", type=int, default=12)
    p.add_argument("--batch", type=int, default=8)
    p.add_argument("--lr", type=float, default=0.004)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--val-count", type=int, default=200)
    p.add_argument("--checkpoint-every", type=int, default=50)
    p.add_argument("--resume", action="store_true")
    p.add_argument("--init", help="start from this checkpoint's (or exported .onnx model's) weights (fine-tuning)")
    p.add_argument("--augment", action="store_true", help="photometric augmentation")
    p.add_argument("--aux-warmup", type=int, default=0,
                   help="first train only the auxiliary heads for this many iterations")
    p.add_argument("--crop-width", type=int, default=0,
                   help="train on a random window of this width of each image (0: whole image)")
    p.add_argument("--scale", type=float, default=1.0,
                   help="train on the images shrunk by this factor (0 < S <= 1; validation stays at full scale)")
    p.add_argument("--zoom", type=float, default=1.0,
                   help="enlarge images by a factor drawn from [1, ZOOM] and cut them back to size (closer views)")
    p.add_argument("--zoom-probability", type=float, default=0.5,
                   help="share of the images --zoom enlarges")
    p.add_argument("--ohem", type=float, default=0.0,
                   help="train on the hard pixels only: true class below this probability (0: every pixel)")
    p.add_argument("--only", nargs="+", help="train only the parameters whose names start with one of these (e.g. spatial)")
    p.add_argument("--teacher", help="distil from this checkpoint: its per-pixel class distribution is a second target")
    p.add_argument("--distill", type=float, default=1.0, help="weight of the distillation loss (with --teacher)")
    p.add_argument("--distill-temperature", type=float, default=2.0, help="softmax temperature of the distillation")
    p.add_argument("--arch", default="v1", help="network size: %s" % ", ".join(ARCHITECTURES))
    p.add_argument("--keep-epochs", action="store_true",
                   help="also keep each epoch's weights as RUN/epoch_NN.pt")
    p.add_argument("--export", help="write RUN/best.pt (or --export-from) to this ONNX file and stop")
    p.add_argument("--export-from", default="best.pt", help="checkpoint in RUN to export")
    args = p.parse_args()
    if args.export:
        from onnx_export import export
        export(os.path.join(args.out, args.export_from), args.export)
        return
    if not args.train or not args.val:
        p.error("--train and --val are required for training")
    if not 1.0 <= args.zoom <= 4.0:
        p.error("--zoom must be in [1, 4], not %g" % args.zoom)
    if not 0.0 <= args.zoom_probability <= 1.0:
        p.error("--zoom-probability must be in [0, 1], not %g" % args.zoom_probability)
    if not 0.0 < args.scale <= 1.0:
        p.error("--scale must be in (0, 1], not %g" % args.scale)
    if not 0.0 <= args.ohem < 1.0:
        p.error("--ohem must be in [0, 1) (0: every pixel), not %g" % args.ohem)
    if args.teacher and not (args.distill > 0.0 and args.distill_temperature > 0.0):
        p.error("--distill and --distill-temperature must be > 0")
    train(args)


if __name__ == "__main__":
    main()
