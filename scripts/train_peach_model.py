#!/usr/bin/python3
"""Train the small peach segmentation network shipped as models/peach_detector.onnx.

The training images are rendered here, with torch tensors only (no image files, no downloads):
peaches are Lambert-shaded spheres seen through a pinhole (orange-yellow skin blending to a red
blush, as drivers/sim_scene.hpp paints them), among flat green elliptic leaves, grey-brown
branches and dull backgrounds (table wood, walls, soil, sky-grey), with colour noise, vignetting
and brightness changes. The label is the peach silhouette where no leaf or branch hides it.

The model is a fully convolutional net (three 3x3 convolutions with dilations 1, 2, 4, then a 1x1
head and a sigmoid): input float32 1x3x120x160 RGB in [0, 1], output float32 1x1x120x160 peach
probability (the mask layout of core/include/handeye/core/dnn_peach_detector.hpp).

Usage (Debian: apt-get install python3-torch, for training only):
    /usr/bin/python3 scripts/train_peach_model.py [--out models/peach_detector.onnx]
        [--images 600] [--epochs 20] [--seed 7] [--threads 1] [--channels 8] [--crop 64]
It prints the pixel IoU on a held-out rendered set; training is deterministic for a seed.
"""
import argparse
import math
import time

import torch
import torch.nn as nn

H, W = 120, 160
FX = 570.0 / 4.0  # the 640x480 camera of camera_model.hpp, downscaled 4x
CX, CY = (W - 1) / 2.0, (H - 1) / 2.0


def rand(g, lo, hi, shape=()):
    return lo + (hi - lo) * torch.rand(shape, generator=g)


def render(g):
    """One image (3xHxW RGB in [0, 1]) and its peach mask (HxW in {0, 1})."""
    v, u = torch.meshgrid(torch.arange(H, dtype=torch.float32),
                          torch.arange(W, dtype=torch.float32), indexing="ij")
    ray = torch.stack([(u - CX) / FX, (v - CY) / FX, torch.ones_like(u)])  # 3xHxW, unit z
    d = ray / ray.norm(dim=0, keepdim=True)
    # Background: a dull colour with a gradient (wood, wall, soil, grey sky).
    bg = rand(g, 0.25, 0.85, (3, 1, 1))
    grey = bg.mean()
    bg = grey + (bg - grey) * rand(g, 0.0, 0.5)  # keep it unsaturated
    img = bg * (1.0 + 0.25 * (u / W - 0.5) * rand(g, -1, 1)) * torch.ones(3, H, W)
    depth = torch.full((H, W), 1e9)
    mask = torch.zeros(H, W)
    # Peaches: spheres at 0.45-1.3 m, radius 25-45 mm.
    light = torch.tensor([rand(g, -0.6, 0.6).item(), rand(g, -0.6, 0.2).item(), -1.0])
    light = light / light.norm()
    for _ in range(int(torch.randint(0, 6, (1,), generator=g))):
        z = rand(g, 450.0, 1300.0).item()
        r = rand(g, 25.0, 45.0).item()
        c = torch.tensor([rand(g, -0.45, 0.45).item() * z, rand(g, -0.35, 0.35).item() * z, z])
        b = (d * c.view(3, 1, 1)).sum(0)
        disc = b * b - (c.dot(c) - r * r)
        hit = disc > 0
        t = b - torch.sqrt(disc.clamp(min=0))
        hit &= t < depth
        p = d * t
        n = (p - c.view(3, 1, 1)) / r
        shade = 0.35 + 0.65 * (-(n * light.view(3, 1, 1)).sum(0)).clamp(min=0)
        skin = torch.tensor([rand(g, 0.85, 0.95).item(), rand(g, 0.55, 0.75).item(),
                             rand(g, 0.12, 0.22).item()])  # RGB orange-yellow
        blush = torch.tensor([rand(g, 0.70, 0.88).item(), rand(g, 0.15, 0.25).item(),
                              rand(g, 0.15, 0.22).item()])  # RGB red
        sun = torch.randn(3, generator=g)
        sun = sun / sun.norm()
        k = ((n * sun.view(3, 1, 1)).sum(0) * 0.5 + 0.5).clamp(0, 1) ** 1.5
        col = skin.view(3, 1, 1) * (1 - k) + blush.view(3, 1, 1) * k
        img = torch.where(hit, col * shade, img)
        depth = torch.where(hit, t, depth)
        mask = torch.where(hit, torch.ones_like(mask), mask)
    # Leaves in front (green ellipses) and branches (grey-brown bars): they hide peach pixels.
    for _ in range(int(torch.randint(0, 6, (1,), generator=g))):
        cu, cv_ = rand(g, 0, W).item(), rand(g, 0, H).item()
        a, bb = rand(g, 6, 28).item(), rand(g, 3, 10).item()
        ang = rand(g, 0, math.pi).item()
        x = (u - cu) * math.cos(ang) + (v - cv_) * math.sin(ang)
        y = -(u - cu) * math.sin(ang) + (v - cv_) * math.cos(ang)
        leaf = (x / a) ** 2 + (y / bb) ** 2 <= 1
        green = torch.tensor([rand(g, 0.12, 0.25).item(), rand(g, 0.45, 0.65).item(),
                              rand(g, 0.12, 0.25).item()]) * rand(g, 0.5, 1.1)
        img = torch.where(leaf, green.view(3, 1, 1) * torch.ones(3, H, W), img)
        mask = torch.where(leaf, torch.zeros_like(mask), mask)
    for _ in range(int(torch.randint(0, 3, (1,), generator=g))):
        cu, cv_ = rand(g, 0, W).item(), rand(g, 0, H).item()
        ang = rand(g, 0, math.pi).item()
        dist = ((u - cu) * math.sin(ang) - (v - cv_) * math.cos(ang)).abs()
        bar = dist <= rand(g, 0.7, 3.0).item()
        brown = torch.tensor([0.36, 0.30, 0.26]) * rand(g, 0.6, 1.3)
        img = torch.where(bar, brown.view(3, 1, 1) * torch.ones(3, H, W), img)
        mask = torch.where(bar, torch.zeros_like(mask), mask)
    # Camera: vignetting, exposure, noise.
    rr = ((u - CX) ** 2 + (v - CY) ** 2) / (CX ** 2 + CY ** 2)
    img = img * (1 - rand(g, 0.0, 0.35) * rr) * rand(g, 0.75, 1.15)
    img = img + 0.015 * torch.randn(3, H, W, generator=g)
    return img.clamp(0, 1), mask


class PeachNet(nn.Module):
    def __init__(self, c=8):
        super().__init__()
        self.body = nn.Sequential(
            nn.Conv2d(3, c, 3, padding=1), nn.ReLU(),
            nn.Conv2d(c, c, 3, padding=2, dilation=2), nn.ReLU(),
            nn.Conv2d(c, c, 3, padding=4, dilation=4), nn.ReLU(),
            nn.Conv2d(c, 1, 1), nn.Sigmoid())

    def forward(self, x):
        return self.body(x)


def dataset(n, seed):
    g = torch.Generator().manual_seed(seed)
    xs, ys = zip(*(render(g) for _ in range(n)))
    return torch.stack(xs), torch.stack(ys).unsqueeze(1)


def iou(model, x, y):
    with torch.no_grad():
        p = model(x) > 0.5
    t = y > 0.5
    return ((p & t).sum() / (p | t).sum().clamp(min=1)).item()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="models/peach_detector.onnx")
    ap.add_argument("--images", type=int, default=600)
    ap.add_argument("--epochs", type=int, default=20)
    ap.add_argument("--channels", type=int, default=8, help="width of the three convolutions")
    ap.add_argument("--crop", type=int, default=64,
                    help="train on random crops of this size (the net is fully convolutional; "
                         "a crop costs a fraction of a full image)")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--threads", type=int, default=1,
                    help="torch intra-op threads (default 1: a shared build machine)")
    args = ap.parse_args()
    if args.threads < 1:
        ap.error("--threads must be >= 1")
    if not 16 <= args.crop <= H:
        ap.error(f"--crop must be in [16, {H}]")
    torch.manual_seed(args.seed)
    torch.set_num_threads(args.threads)
    torch.set_num_interop_threads(1)
    start = time.time()
    x, y = dataset(args.images, args.seed)
    xv, yv = dataset(200, args.seed + 1000)
    print(f"rendered {args.images} + 200 held-out images in {time.time() - start:.0f} s, peach "
          f"pixels {y.mean().item():.3f} of the training set", flush=True)
    model = PeachNet(args.channels)
    print(f"{sum(p.numel() for p in model.parameters())} parameters", flush=True)
    opt = torch.optim.Adam(model.parameters(), lr=1e-2)
    bce = nn.BCELoss()

    def loss_fn(p, t):
        # Peach pixels are a few percent of an image: plain BCE settles on "no peach anywhere"
        # (held-out IoU 0 after 5 epochs). The soft Dice term scores the overlap itself.
        inter = (p * t).sum()
        dice = 1.0 - (2.0 * inter + 1.0) / (p.sum() + t.sum() + 1.0)
        return bce(p, t) + dice
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, args.epochs)
    for epoch in range(args.epochs):
        perm = torch.randperm(len(x))
        for i in range(0, len(x), 32):
            idx = perm[i:i + 32]
            oy = int(torch.randint(0, H - args.crop + 1, (1,)))
            ox = int(torch.randint(0, W - args.crop + 1, (1,)))
            xb = x[idx][:, :, oy:oy + args.crop, ox:ox + args.crop]
            yb = y[idx][:, :, oy:oy + args.crop, ox:ox + args.crop]
            opt.zero_grad()
            loss = loss_fn(model(xb), yb)
            loss.backward()
            opt.step()
        sched.step()
        last = epoch + 1 == args.epochs
        held_out = f", held-out IoU {iou(model, xv, yv):.3f}" if (epoch + 1) % 5 == 0 or last else ""
        print(f"epoch {epoch + 1}/{args.epochs}: loss {loss.item():.4f}{held_out} "
              f"({time.time() - start:.0f} s)", flush=True)
    model.eval()
    torch.onnx.export(model, torch.zeros(1, 3, H, W), args.out, opset_version=11,
                      input_names=["image"], output_names=["peach_probability"])
    print(f"wrote {args.out}; held-out pixel IoU {iou(model, xv, yv):.3f}")


if __name__ == "__main__":
    main()
