"""BiSeNet v1 (Yu et al. 2018), sized for two CPU cores at 512 x 288.

The parts of the paper, each a module below:
  * spatial path: three stride-2 3x3 conv-BN-ReLU layers and a 1x1 projection, 1/8 of the
    input, wide enough to keep boundaries;
  * context path: a light ResNet-like backbone (a stride-4 stem and one basic block per stage
    at 1/8, 1/16, 1/32), attention refinement modules (ARM) on the 1/16 and 1/32 features and
    global average pooling of the 1/32 features as global context;
  * feature fusion module (FFM): concatenation, 1x1 conv-BN-ReLU and channel attention;
  * a 3x3 + 1x1 head at 1/8, bilinear upsampling to the input size;
  * auxiliary heads on the two context outputs, used for the training loss only.

`DeployedBiSeNet` wraps the network for export: it takes raw BGR 0-255 (what OpenCV gives the
C++ side), normalises inside the graph and returns per-pixel softmax probabilities.
Upsampling uses fixed output sizes (the export input is fixed at 1x3x288x512), so the ONNX
graph holds constant Resize sizes that OpenCV 4.6 imports.
"""

import torch
import torch.nn as nn
import torch.nn.functional as F

# Per-channel mean and std of the training images, BGR order, 0-255 scale.
BGR_MEAN = (118.0, 122.0, 124.0)
BGR_STD = (58.0, 56.0, 57.0)


class ConvBNReLU(nn.Sequential):
    def __init__(self, cin, cout, k=3, stride=1):
        super().__init__(
            nn.Conv2d(cin, cout, k, stride, k // 2, bias=False),
            nn.BatchNorm2d(cout),
            nn.ReLU(inplace=True),
        )


class BasicBlock(nn.Module):
    """ResNet basic block: two 3x3 convs with a projected shortcut when the shape changes."""

    def __init__(self, cin, cout, stride):
        super().__init__()
        self.conv1 = ConvBNReLU(cin, cout, 3, stride)
        self.conv2 = nn.Sequential(nn.Conv2d(cout, cout, 3, 1, 1, bias=False), nn.BatchNorm2d(cout))
        self.shortcut = None
        if stride != 1 or cin != cout:
            self.shortcut = nn.Sequential(
                nn.Conv2d(cin, cout, 1, stride, bias=False), nn.BatchNorm2d(cout)
            )

    def forward(self, x):
        identity = x if self.shortcut is None else self.shortcut(x)
        return F.relu(self.conv2(self.conv1(x)) + identity)

    def start_as_identity(self):
        """Zero the last BatchNorm: the block returns relu(x), which is x for the
        non-negative output of the block before it (bisenet.grow_from)."""
        nn.init.zeros_(self.conv2[1].weight)
        nn.init.zeros_(self.conv2[1].bias)


class Bottleneck(nn.Module):
    """ResNet bottleneck block (1x1 down to `mid`, 3x3, 1x1 back up, identity shortcut): depth
    and receptive field for few weights and little work, for the 1/16 and 1/32 stages."""

    def __init__(self, c, mid):
        super().__init__()
        self.reduce = ConvBNReLU(c, mid, 1, 1)
        self.conv = ConvBNReLU(mid, mid, 3, 1)
        self.expand = nn.Sequential(nn.Conv2d(mid, c, 1, bias=False), nn.BatchNorm2d(c))

    def forward(self, x):
        return F.relu(self.expand(self.conv(self.reduce(x))) + x)

    def start_as_identity(self):
        nn.init.zeros_(self.expand[1].weight)
        nn.init.zeros_(self.expand[1].bias)


class SpatialPath(nn.Sequential):
    def __init__(self, width=(16, 32, 64), out=64):
        super().__init__(
            ConvBNReLU(3, width[0], 3, 2),
            ConvBNReLU(width[0], width[1], 3, 2),
            ConvBNReLU(width[1], width[2], 3, 2),
            ConvBNReLU(width[2], out, 1, 1),
        )


class Backbone(nn.Module):
    """Stride-4 stem, then blocks[i] basic blocks per stage (1/8, 1/16, 1/32), then
    bottlenecks[j] bottleneck blocks (3/8 of the width inside) at 1/16 and 1/32; returns the 1/16 and
    1/32 features. A stage's blocks after its first sit in `stageN_more`, its bottlenecks in
    `stageN_extra`: empty (weightless) Sequentials where there are none, so that models
    without them keep their names."""

    def __init__(self, width=(16, 32, 48, 96, 192), blocks=(1, 1, 1), bottlenecks=(0, 0)):
        super().__init__()
        self.stem = nn.Sequential(ConvBNReLU(3, width[0], 3, 2), ConvBNReLU(width[0], width[1], 3, 2))
        self.stage8 = BasicBlock(width[1], width[2], 2)
        self.stage16 = BasicBlock(width[2], width[3], 2)
        self.stage32 = BasicBlock(width[3], width[4], 2)
        for name, c, n in (("stage8_more", width[2], blocks[0]), ("stage16_more", width[3], blocks[1]),
                           ("stage32_more", width[4], blocks[2])):
            setattr(self, name, nn.Sequential(*[BasicBlock(c, c, 1) for _ in range(n - 1)]))
        for name, c, n in (("stage16_extra", width[3], bottlenecks[0]), ("stage32_extra", width[4], bottlenecks[1])):
            setattr(self, name, nn.Sequential(*[Bottleneck(c, c * 3 // 8) for _ in range(n)]))

    def forward(self, x):
        x = self.stage8_more(self.stage8(self.stem(x)))
        f16 = self.stage16_extra(self.stage16_more(self.stage16(x)))
        f32 = self.stage32_extra(self.stage32_more(self.stage32(f16)))
        return f16, f32


class AttentionRefinement(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.conv = ConvBNReLU(cin, cout, 3, 1)
        self.attention = nn.Sequential(nn.Conv2d(cout, cout, 1, bias=False), nn.BatchNorm2d(cout))

    def forward(self, x):
        x = self.conv(x)
        a = torch.sigmoid(self.attention(F.adaptive_avg_pool2d(x, 1)))
        return x * a


class ContextPath(nn.Module):
    def __init__(self, width=(16, 32, 48, 96, 192), out=64, blocks=(1, 1, 1), bottlenecks=(0, 0)):
        super().__init__()
        self.backbone = Backbone(width, blocks, bottlenecks)
        self.arm16 = AttentionRefinement(width[3], out)
        self.arm32 = AttentionRefinement(width[4], out)
        self.global_context = ConvBNReLU(width[4], out, 1, 1)
        self.refine32 = ConvBNReLU(out, out, 3, 1)
        self.refine16 = ConvBNReLU(out, out, 3, 1)

    def forward(self, x, size8):
        f16, f32 = self.backbone(x)
        h16, w16 = f16.shape[2:]
        h32, w32 = f32.shape[2:]
        # Global context broadcast by nearest upsampling to a fixed size: a plain Resize
        # node, which OpenCV 4.6 imports (unlike a broadcasting Add of a 1x1 map).
        g = self.global_context(F.adaptive_avg_pool2d(f32, 1))
        g = F.interpolate(g, size=(int(h32), int(w32)), mode="nearest")
        c32 = self.arm32(f32) + g
        c32_up = self.refine32(F.interpolate(c32, size=(int(h16), int(w16)), mode="nearest"))
        c16 = self.arm16(f16) + c32_up
        c16_up = self.refine16(F.interpolate(c16, size=size8, mode="nearest"))
        return c16_up, c32_up, c16


class FeatureFusion(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.conv = ConvBNReLU(cin, cout, 1, 1)
        self.attention = nn.Sequential(
            nn.Conv2d(cout, cout // 4, 1),
            nn.ReLU(inplace=True),
            nn.Conv2d(cout // 4, cout, 1),
            nn.Sigmoid(),
        )

    def forward(self, spatial, context):
        x = self.conv(torch.cat([spatial, context], dim=1))
        return x + x * self.attention(F.adaptive_avg_pool2d(x, 1))


class Head(nn.Sequential):
    def __init__(self, cin, mid, classes):
        super().__init__(ConvBNReLU(cin, mid, 3, 1), nn.Conv2d(mid, classes, 1))


# Named sizes. "v1" is the shipped model's (1.04 M parameters). The others add capacity where
# it costs little time: at 1/16 and 1/32 of 512 x 288 a block works on 32 x 18 and 16 x 9
# pixels, while the full-resolution layers stay as they are. Parameters are bounded by the
# 8 MB model file (2 M in fp32); latencies are measured with semex_bench_seg (MODEL_CARD.md).
ARCHITECTURES = {
    "v1": dict(spatial=(16, 32, 64), context=(16, 32, 48, 96, 192), fused=64, blocks=(1, 1, 1)),
    "deep": dict(spatial=(16, 32, 64), context=(16, 32, 48, 128, 192), fused=64, blocks=(1, 2, 1)),
    "deeper": dict(spatial=(16, 32, 64), context=(16, 32, 48, 128, 160), fused=64, blocks=(1, 2, 2)),
    # "deeper" with two bottleneck blocks at 1/16 (128 -> 48 -> 128) and two at 1/32
    # (160 -> 60 -> 160): depth and receptive field where the errors are (whole regions, see
    # MODEL_CARD.md) for 0.18 M weights and 6 % more work. Grown from a trained "deeper" with
    # the new blocks starting as the identity (grow_from): fine-tuning starts from its output.
    "deepest": dict(spatial=(16, 32, 64), context=(16, 32, 48, 128, 160), fused=64, blocks=(1, 2, 2),
                    bottlenecks=(2, 2)),
}


def grow_from(net, state_dict):
    """Loads a smaller network's weights (state_dict, of the same widths) into net, whose
    backbone stages may have more blocks; each block the smaller one lacks starts as the
    identity: its last BatchNorm's weight and bias are zero, so the block returns
    relu(0 + x) = x (x, the block before's output, is already non-negative). Returns the
    names of the blocks added. Any other difference (a width, a missing module) is an error."""
    own = net.state_dict()
    unexpected = [k for k in state_dict if k not in own]
    if unexpected:
        raise ValueError("weights not in the larger network: %s" % ", ".join(unexpected[:5]))
    for k, v in state_dict.items():
        if own[k].shape != v.shape:
            raise ValueError("%s: shape %s, the larger network's %s" % (k, tuple(v.shape), tuple(own[k].shape)))
    missing = [k for k in own if k not in state_dict]
    added = sorted({".".join(k.split(".")[:4]) for k in missing})
    modules = dict(net.named_modules())
    for block in added:
        parts = block.split(".")
        if (len(parts) != 4 or parts[:2] != ["context", "backbone"] or
                not parts[2].endswith(("_more", "_extra")) or not hasattr(modules[block], "start_as_identity")):
            raise ValueError("%s: only extra blocks of a backbone stage can be grown" % block)
    net.load_state_dict(state_dict, strict=False)
    for block in added:
        modules[block].start_as_identity()
    return added


def build(arch, num_classes):
    """The network of a named size (ARCHITECTURES)."""
    if arch not in ARCHITECTURES:
        raise ValueError("unknown architecture %r (known: %s)" % (arch, ", ".join(ARCHITECTURES)))
    return BiSeNet(num_classes, **ARCHITECTURES[arch])


class BiSeNet(nn.Module):
    def __init__(self, num_classes, spatial=(16, 32, 64), context=(16, 32, 48, 96, 192), fused=64,
                 blocks=(1, 1, 1), bottlenecks=(0, 0)):
        super().__init__()
        self.spatial = SpatialPath(spatial, fused)
        self.context = ContextPath(context, fused, blocks, bottlenecks)
        self.ffm = FeatureFusion(2 * fused, fused)
        self.head = Head(fused, 32, num_classes)
        self.aux16 = Head(fused, 32, num_classes)
        self.aux32 = Head(fused, 32, num_classes)
        self.detach_aux = False

    def forward(self, x, at_eighth=False):
        """Normalised input -> logits at input size (and the two auxiliary logits in training);
        at_eighth (eval only): the main head's logits at 1/8 of the input size, not upsampled.
        (One forward for both, so that the export, which calls the network as a module,
        names its nodes /net/... either way: onnx_import.py maps those names to modules.)"""
        h, w = x.shape[2:]
        sp = self.spatial(x)
        c8, c16, _ = self.context(x, (int(sp.shape[2]), int(sp.shape[3])))
        logits8 = self.head(self.ffm(sp, c8))
        if at_eighth and not self.training:
            return logits8
        logits = F.interpolate(logits8, size=(int(h), int(w)), mode="bilinear", align_corners=False)
        if not self.training:
            return logits
        if self.detach_aux:  # auxiliary heads learn without moving the features they read
            c8, c16 = c8.detach(), c16.detach()
        a16 = F.interpolate(self.aux16(c8), size=(h, w), mode="bilinear", align_corners=False)
        a32 = F.interpolate(self.aux32(c16), size=(h, w), mode="bilinear", align_corners=False)
        return logits, a16, a32


def normalise(bgr):
    """BGR 0-255 float tensor (N,3,H,W) -> the network's input."""
    mean = torch.tensor(BGR_MEAN, dtype=bgr.dtype).view(1, 3, 1, 1)
    std = torch.tensor(BGR_STD, dtype=bgr.dtype).view(1, 3, 1, 1)
    return (bgr - mean) / std


# Where the deployed network takes its softmax (the sidecar's "softmax_at"):
#   "quarter" the head's logits (1/8 of the input) upsampled bilinearly to 1/4, softmax
#             there, the probabilities upsampled bilinearly to the input size (a convex
#             combination, so they still sum to one). Exports from 2026-12-18 on.
#   "eighth"  softmax on the 1/8 logits, the probabilities upsampled 8x.
#   "input"   softmax on the logits upsampled to the input size: the order of the training
#             loss. Earlier exports; a sidecar without the key means this.
# OpenCV DNN's Softmax over 5 x 288 x 512 took 7.7 of the 61 ms of a frame (its axis-1
# softmax is slow); at 1/4 it takes 0.5 ms. The orders differ only where interpolating the
# probabilities ranks the classes otherwise than interpolating the logits: near class
# boundaries, over the interpolation's span. Measured on the shipped model (500 images):
# "quarter" scores val / test mIoU 0.7626 / 0.7327 against 0.7625 / 0.7329 for "input";
# "eighth" loses 0.003 (mostly sky, whose logits have the largest margins).
SOFTMAX_AT = ("quarter", "eighth", "input")


class DeployedBiSeNet(nn.Module):
    """Raw BGR 0-255 in, per-pixel class probabilities out (softmax over dim 1)."""

    def __init__(self, net, softmax_at="quarter"):
        super().__init__()
        if softmax_at not in SOFTMAX_AT:
            raise ValueError("softmax_at %r: one of %s" % (softmax_at, ", ".join(SOFTMAX_AT)))
        self.net = net
        self.softmax_at = softmax_at
        self.register_buffer("scale", 1.0 / torch.tensor(BGR_STD).view(1, 3, 1, 1))
        self.register_buffer("shift", -torch.tensor(BGR_MEAN).view(1, 3, 1, 1) / torch.tensor(BGR_STD).view(1, 3, 1, 1))

    def forward(self, bgr):
        x = bgr * self.scale + self.shift
        if self.softmax_at == "input":
            return torch.softmax(self.net(x), dim=1)
        h, w = bgr.shape[2:]
        logits = self.net(x, at_eighth=True)
        if self.softmax_at == "quarter":
            logits = F.interpolate(logits, size=(int(h) // 4, int(w) // 4), mode="bilinear",
                                   align_corners=False)
        probabilities = torch.softmax(logits, dim=1)
        return F.interpolate(probabilities, size=(int(h), int(w)), mode="bilinear", align_corners=False)
