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
    """Three stride-2 3x3 conv-BN-ReLU and a 1x1 projection, 1/8 of the input. from_stem (the
    "_shared" sizes): the first two are the context backbone's stem, whose 1/4 output (stem
    channels) this path reads; only the third conv and the projection are its own."""

    def __init__(self, width=(16, 32, 64), out=64, from_stem=0):
        if from_stem:
            super().__init__(ConvBNReLU(from_stem, width[2], 3, 2), ConvBNReLU(width[2], out, 1, 1))
            return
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
        """-> the 1/16 and 1/32 features, and the stem's 1/4 output (a shared spatial path
        reads it)."""
        stem = self.stem(x)
        x = self.stage8_more(self.stage8(stem))
        f16 = self.stage16_extra(self.stage16_more(self.stage16(x)))
        f32 = self.stage32_extra(self.stage32_more(self.stage32(f16)))
        return f16, f32, stem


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

    def forward(self, x, size8, upsample_refines=None):
        """-> the refined 1/8 and 1/16 context features, the 1/16 features before refinement and
        the stem's output. upsample_refines: (refine32, refine16) that each do a nearest 2x
        upsampling and its refine conv-BN-ReLU in one (the deployed graph's deconvolutions),
        in their place."""
        f16, f32, stem = self.backbone(x)
        h16, w16 = f16.shape[2:]
        h32, w32 = f32.shape[2:]
        # Global context broadcast by nearest upsampling to a fixed size: a plain Resize
        # node, which OpenCV 4.6 imports (unlike a broadcasting Add of a 1x1 map).
        g = self.global_context(F.adaptive_avg_pool2d(f32, 1))
        g = F.interpolate(g, size=(int(h32), int(w32)), mode="nearest")
        c32 = self.arm32(f32) + g
        if upsample_refines:
            c32_up = upsample_refines[0](c32)
        else:
            c32_up = self.refine32(F.interpolate(c32, size=(int(h16), int(w16)), mode="nearest"))
        c16 = self.arm16(f16) + c32_up
        if upsample_refines:
            c16_up = upsample_refines[1](c16)
        else:
            c16_up = self.refine16(F.interpolate(c16, size=size8, mode="nearest"))
        return c16_up, c32_up, c16, stem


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
# 8 MB model file (2 M in fp32); latencies are measured with semex_bench_seg (docs/models/training_log.md).
ARCHITECTURES = {
    "v1": dict(spatial=(16, 32, 64), context=(16, 32, 48, 96, 192), fused=64, blocks=(1, 1, 1)),
    "deep": dict(spatial=(16, 32, 64), context=(16, 32, 48, 128, 192), fused=64, blocks=(1, 2, 1)),
    "deeper": dict(spatial=(16, 32, 64), context=(16, 32, 48, 128, 160), fused=64, blocks=(1, 2, 2)),
    # "deeper" with two bottleneck blocks at 1/16 (128 -> 48 -> 128) and two at 1/32
    # (160 -> 60 -> 160): depth and receptive field where the errors are (whole regions, see
    # docs/models/training_log.md) for 0.18 M weights and 6 % more work. Grown from a trained "deeper" with
    # the new blocks starting as the identity (grow_from): fine-tuning starts from its output.
    "deepest": dict(spatial=(16, 32, 64), context=(16, 32, 48, 128, 160), fused=64, blocks=(1, 2, 2),
                    bottlenecks=(2, 2)),
    # "deepest" whose spatial path reads the context stem's 1/4 output instead of computing its
    # own first two layers (SpatialPath from_stem): those convs at 1/2 and 1/4 on 3 and 16
    # input channels run at a quarter to a half of the deeper 3x3 convs' speed in OpenCV DNN and
    # took 3.8 of run 16's 36 ms (getPerfProfile, docs/models/training_log.md "Run 23"). Made from a trained
    # "deepest" by share_stem_from, then distilled from it (train_bisenet.py --teacher).
    "deepest_shared": dict(spatial=(16, 32, 64), context=(16, 32, 48, 128, 160), fused=64, blocks=(1, 2, 2),
                           bottlenecks=(2, 2), spatial_from_stem=True),
}


def share_stem_from(net, state_dict):
    """Loads a trained network of the same size with its own spatial path (state_dict) into
    net, whose spatial path reads the stem (SpatialPath from_stem): every weight but the
    spatial path's first two layers, which net has no more; the third layer and the
    projection keep theirs (spatial.2 -> spatial.0, spatial.3 -> spatial.1: the same shapes,
    since the stem's output has the width of those layers' input). Returns the names dropped."""
    renamed, dropped = {}, []
    for k, v in state_dict.items():
        if k.startswith(("spatial.0.", "spatial.1.")):
            dropped.append(k)
        elif k.startswith("spatial.2."):
            renamed["spatial.0." + k[len("spatial.2."):]] = v
        elif k.startswith("spatial.3."):
            renamed["spatial.1." + k[len("spatial.3."):]] = v
        else:
            renamed[k] = v
    own = net.state_dict()
    if set(renamed) != set(own):
        raise ValueError("weights differ from the shared network's: %s" %
                         ", ".join(sorted(set(renamed) ^ set(own))[:5]))
    for k, v in renamed.items():
        if own[k].shape != v.shape:
            raise ValueError("%s: shape %s, the shared network's %s" % (k, tuple(v.shape), tuple(own[k].shape)))
    net.load_state_dict(renamed)
    return dropped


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
                 blocks=(1, 1, 1), bottlenecks=(0, 0), spatial_from_stem=False):
        super().__init__()
        self.spatial_from_stem = spatial_from_stem
        self.spatial = SpatialPath(spatial, fused, context[1] if spatial_from_stem else 0)
        self.context = ContextPath(context, fused, blocks, bottlenecks)
        self.ffm = FeatureFusion(2 * fused, fused)
        self.head = Head(fused, 32, num_classes)
        self.aux16 = Head(fused, 32, num_classes)
        self.aux32 = Head(fused, 32, num_classes)
        self.detach_aux = False

    def forward(self, x, at_eighth=False, upsample_refines=None):
        """Normalised input -> logits at input size (and the two auxiliary logits in training);
        at_eighth (eval only): the main head's logits at 1/8 of the input size, not upsampled.
        (One forward for both, so that the export, which calls the network as a module,
        names its nodes /net/... either way: onnx_import.py maps those names to modules.)"""
        h, w = x.shape[2:]
        # Both paths end at 1/8: three stride-2 3x3 convs with padding 1 give ceil(n / 8).
        size8 = (-(-int(h) // 8), -(-int(w) // 8))
        # The context path first, so that a shared spatial path can read its stem (called
        # inside the context path, the stem's nodes keep their names in the export).
        c8, c16, _, stem = self.context(x, size8, upsample_refines)
        sp = self.spatial(stem if self.spatial_from_stem else x)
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

# How the deployed graph computes the context path's two refinements (the sidecar's
# "refine_upsampling"):
#   "deconvolution" one ConvTranspose (4x4 kernel, stride 2, padding 1) from the coarse
#                   features (upsample_as_deconvolution): exports from 2026-12-21 on;
#   "resize"        a nearest 2x Resize, then the 3x3 conv: the training graph; earlier
#                   exports, and a sidecar without the key.
# The two are the same function; the first has no Resize and does 4/9 of the multiplies
# (16 taps per input pixel against 9 per output pixel, four times as many): 4 % of the frame
# in OpenCV DNN (docs/models/training_log.md "Latency").
REFINE_UPSAMPLING = ("deconvolution", "resize")


def folded(conv_bn):
    """(weight, bias) of a Conv2d without bias followed by an eval-mode BatchNorm2d, as one conv."""
    conv, bn = conv_bn[0], conv_bn[1]
    scale = bn.weight / torch.sqrt(bn.running_var + bn.eps)
    bias = bn.bias - bn.running_mean * scale
    if conv.bias is not None:
        bias = bias + conv.bias * scale
    return (conv.weight * scale.view(-1, 1, 1, 1)).detach(), bias.detach()


# Along one axis, nearest 2x upsampling then a 3-tap conv (padding 1) with taps w0 w1 w2 is
# y[2i] = w0 x[i-1] + (w1 + w2) x[i] and y[2i+1] = (w0 + w1) x[i] + w2 x[i+1] (x is 0 outside,
# as the padded upsampled row), which is a transposed conv y[2i + k - 1] += K[k] x[i] with
# K = (w2, w1 + w2, w0 + w1, w0): rows of TAPS_TO_DECONV, [k, d]. A 3x3 kernel becomes
# TAPS_TO_DECONV W TAPS_TO_DECONV^T, 4x4; DECONV_TO_TAPS takes it back (w0 = K3, w1 = K1 - K0,
# w2 = K0; onnx_import.py).
TAPS_TO_DECONV = ((0.0, 0.0, 1.0), (0.0, 1.0, 1.0), (1.0, 1.0, 0.0), (1.0, 0.0, 0.0))
DECONV_TO_TAPS = ((0.0, 0.0, 0.0, 1.0), (-1.0, 1.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))


def upsample_as_deconvolution(conv_bn_relu):
    """A ConvTranspose2d + ReLU that computes conv_bn_relu(nearest 2x upsampling of x) exactly
    (to float rounding): conv_bn_relu a 3x3, stride-1, padding-1 ConvBNReLU in eval mode."""
    weight, bias = folded(conv_bn_relu)
    if tuple(weight.shape[2:]) != (3, 3) or conv_bn_relu[0].stride != (1, 1) or conv_bn_relu[0].padding != (1, 1):
        raise ValueError("only a 3x3 conv of stride 1 and padding 1 becomes a deconvolution")
    m = torch.tensor(TAPS_TO_DECONV, dtype=weight.dtype)
    kernel = torch.einsum("kd,le,oide->oikl", m, m, weight)  # out, in, 4, 4
    deconv = nn.ConvTranspose2d(weight.shape[1], weight.shape[0], 4, stride=2, padding=1)
    with torch.no_grad():
        deconv.weight.copy_(kernel.transpose(0, 1))  # ConvTranspose2d keeps in, out, kh, kw
        deconv.bias.copy_(bias)
    return nn.Sequential(deconv, nn.ReLU(inplace=True))


class DeployedBiSeNet(nn.Module):
    """Raw BGR 0-255 in, per-pixel class probabilities out (softmax over dim 1)."""

    def __init__(self, net, softmax_at="quarter", refine_upsampling="resize"):
        super().__init__()
        if softmax_at not in SOFTMAX_AT:
            raise ValueError("softmax_at %r: one of %s" % (softmax_at, ", ".join(SOFTMAX_AT)))
        if refine_upsampling not in REFINE_UPSAMPLING:
            raise ValueError("refine_upsampling %r: one of %s" % (refine_upsampling, ", ".join(REFINE_UPSAMPLING)))
        self.net = net
        self.softmax_at = softmax_at
        self.refine_upsampling = refine_upsampling
        # Built from the network's weights as they are now (eval-mode BatchNorms): for export.
        self.refine32 = self.refine16 = None
        if refine_upsampling == "deconvolution":
            self.refine32 = upsample_as_deconvolution(net.context.refine32)
            self.refine16 = upsample_as_deconvolution(net.context.refine16)
        self.register_buffer("scale", 1.0 / torch.tensor(BGR_STD).view(1, 3, 1, 1))
        self.register_buffer("shift", -torch.tensor(BGR_MEAN).view(1, 3, 1, 1) / torch.tensor(BGR_STD).view(1, 3, 1, 1))

    def forward(self, bgr):
        x = bgr * self.scale + self.shift
        refines = (self.refine32, self.refine16) if self.refine32 is not None else None
        if self.softmax_at == "input":
            return torch.softmax(self.net(x, upsample_refines=refines), dim=1)
        h, w = bgr.shape[2:]
        logits = self.net(x, at_eighth=True, upsample_refines=refines)
        if self.softmax_at == "quarter":
            logits = F.interpolate(logits, size=(int(h) // 4, int(w) // 4), mode="bilinear",
                                   align_corners=False)
        probabilities = torch.softmax(logits, dim=1)
        return F.interpolate(probabilities, size=(int(h), int(w)), mode="bilinear", align_corners=False)
