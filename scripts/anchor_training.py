"""PyTorch-eager side of the training-speed anchor (scripts/anchor-training.sh).

Builds the project's three IKNet architectures (src/nets/{original,improved,focused}.rs), the
pose loss of src/nets/loss.rs (paper eq. 5: mean Euclidean position error + 0.5 * mean
2*acos(|<q_hat, q>|) + 0.2 * joint-limit penalty) through a differentiable FK written the way a
PyTorch user would (quaternion product chain, as src/nets/torch_fk.rs), Adam (lr 1e-3, L2 weight
decay 1e-5), batch 128, one intra-op thread, and times single optimiser steps.

The FK is parsed here from the same URDF (fixed joints folded into the next joint's origin) and
checked against the poses that `iknet-bench dataset generate` wrote, so both sides train the same
arm on the same data.

Usage: anchor_training.py URDF DATASET_CSV [--steps N] [--warmup N] [--seed S]
Prints one JSON object: {"torch": version, "threads": 1, "archs": {name: {median_ms, ...}}}.
"""
import argparse
import csv
import json
import math
import statistics
import time
import xml.etree.ElementTree as ET

import torch
from torch import nn

TOOL_LINK = "end_effector_link"


def floats(text, default):
    return [float(v) for v in text.split()] if text is not None else default


def parse_chain(urdf_path):
    """Revolute joints on the root -> TOOL_LINK path with fixed joints folded in, as ArmChain."""
    root = ET.parse(urdf_path).getroot()
    by_child = {}
    for j in root.findall("joint"):
        origin = j.find("origin")
        axis = j.find("axis")
        limit = j.find("limit")
        by_child[j.find("child").get("link")] = {
            "name": j.get("name"),
            "type": j.get("type"),
            "parent": j.find("parent").get("link"),
            "xyz": floats(origin.get("xyz") if origin is not None else None, [0.0] * 3),
            "rpy": floats(origin.get("rpy") if origin is not None else None, [0.0] * 3),
            "axis": floats(axis.get("xyz") if axis is not None else None, [1.0, 0.0, 0.0]),
            "lower": float(limit.get("lower", 0)) if limit is not None else 0.0,
            "upper": float(limit.get("upper", 0)) if limit is not None else 0.0,
        }
    path, link = [], TOOL_LINK
    while link in by_child:
        path.append(by_child[link])
        link = by_child[link]["parent"]
    path.reverse()
    # Each element: a constant transform (xyz, rpy) followed by a revolute axis, or the tool.
    return [j for j in path], [j for j in path if j["type"] == "revolute"]


def rpy_quat(rpy):
    sr, cr = math.sin(rpy[0] / 2), math.cos(rpy[0] / 2)
    sp, cp = math.sin(rpy[1] / 2), math.cos(rpy[1] / 2)
    sy, cy = math.sin(rpy[2] / 2), math.cos(rpy[2] / 2)
    return [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]


def quat_mul(a, b):
    ax, ay, az, aw = a.unbind(-1)
    bx, by, bz, bw = b.unbind(-1)
    return torch.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        -1,
    )


def quat_rotate(q, v):
    u, w = q[..., :3], q[..., 3:]
    uv = torch.cross(u, v.expand_as(u), dim=-1)
    return v + 2.0 * (w * uv + torch.cross(u, uv, dim=-1))


class Fk:
    """Differentiable FK of the parsed chain: joints [N,4] -> (positions [N,3], quaternions [N,4])."""

    def __init__(self, path, dtype):
        self.steps = []
        for j in path:
            off = torch.tensor([j["xyz"]], dtype=dtype)
            rot = torch.tensor([rpy_quat(j["rpy"])], dtype=dtype) if any(j["rpy"]) else None
            n = math.sqrt(sum(a * a for a in j["axis"]))
            axis = torch.tensor([[a / n for a in j["axis"]]], dtype=dtype)
            self.steps.append((off, rot, axis if j["type"] == "revolute" else None))

    def __call__(self, joints):
        n = joints.shape[0]
        pos = torch.zeros(n, 3, dtype=joints.dtype)
        q = torch.tensor([[0.0, 0.0, 0.0, 1.0]], dtype=joints.dtype).expand(n, 4)
        k = 0
        for off, rot, axis in self.steps:
            pos = pos + quat_rotate(q, off)
            if rot is not None:
                q = quat_mul(q, rot)
            if axis is not None:
                half = joints[:, k : k + 1] * 0.5
                q = quat_mul(q, torch.cat([torch.sin(half) * axis, torch.cos(half)], 1))
                k += 1
        return pos, q


def kaiming(linear):
    nn.init.kaiming_normal_(linear.weight, nonlinearity="relu")
    nn.init.zeros_(linear.bias)
    return linear


class Original(nn.Module):
    """Linear -> ReLU -> Dropout(0.1) per hidden layer 400/300/200/100/50, PyTorch default init."""

    def __init__(self):
        super().__init__()
        dims, layers = [7, 400, 300, 200, 100, 50], []
        for a, b in zip(dims, dims[1:]):
            layers += [nn.Linear(a, b), nn.ReLU(), nn.Dropout(0.1)]
        self.layers = nn.Sequential(*layers, nn.Linear(50, 4))

    def forward(self, x):
        return self.layers(x)


class Block(nn.Module):
    def __init__(self, i, o, p):
        super().__init__()
        self.fc1, self.bn1 = kaiming(nn.Linear(i, o)), nn.BatchNorm1d(o)
        self.fc2, self.bn2 = kaiming(nn.Linear(o, o)), nn.BatchNorm1d(o)
        self.skip = kaiming(nn.Linear(i, o)) if i != o else None
        self.drop = nn.Dropout(p)

    def forward(self, x):
        z = self.drop(torch.relu(self.bn1(self.fc1(x))))
        z = self.bn2(self.fc2(z))
        return torch.relu(z + (self.skip(x) if self.skip is not None else x))


class Improved(nn.Module):
    """Input Linear(7,128)+BN+ReLU, residual blocks 128->128 and 128->64 (dropout 0.1), Linear(64,4)."""

    def __init__(self):
        super().__init__()
        self.input, self.input_bn = kaiming(nn.Linear(7, 128)), nn.BatchNorm1d(128)
        self.blocks = nn.ModuleList([Block(128, 128, 0.1), Block(128, 64, 0.1)])
        self.output = kaiming(nn.Linear(64, 4))

    def forward(self, x):
        h = torch.relu(self.input_bn(self.input(x)))
        for b in self.blocks:
            h = b(h)
        return self.output(h)


class Focused(nn.Module):
    """Position (3->64) and orientation (4->64) branches, fc 128->128->64, Linear(64,4); dropout 0.05."""

    def __init__(self):
        super().__init__()
        self.pos, self.orient = kaiming(nn.Linear(3, 64)), kaiming(nn.Linear(4, 64))
        self.fc1, self.fc2 = kaiming(nn.Linear(128, 128)), kaiming(nn.Linear(128, 64))
        self.output = kaiming(nn.Linear(64, 4))
        self.drop = nn.Dropout(0.05)

    def forward(self, x):
        hp = self.drop(torch.relu(self.pos(x[:, :3])))
        ho = self.drop(torch.relu(self.orient(x[:, 3:])))
        h = self.drop(torch.relu(self.fc1(torch.cat([hp, ho], 1))))
        return self.output(torch.relu(self.fc2(h)))


def pose_loss(fk, lower, upper, pred, target):
    """src/nets/loss.rs: w_pos 1.0, w_orient 0.5, w_limit 0.2."""
    pos, q = fk(pred)
    e_pos = (pos - target[:, :3]).square().sum(1).sqrt().mean()
    tq = target[:, 3:] / target[:, 3:].norm(dim=1, keepdim=True).clamp_min(1e-12)
    dot = (q * tq).sum(1).abs().clamp(0.0, 1.0 - 1e-6)
    e_orient = (2.0 * torch.acos(dot)).mean()
    limit = (torch.relu(pred - upper).square() + torch.relu(lower - pred).square()).sum(1).mean()
    return e_pos + 0.5 * e_orient + 0.2 * limit


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("urdf")
    ap.add_argument("dataset")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--warmup", type=int, default=50)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--batch", type=int, default=128)
    args = ap.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(args.seed)

    path, revolute = parse_chain(args.urdf)
    with open(args.dataset) as f:
        rows = [[float(v) for v in r] for r in list(csv.reader(f))[1:]]
    data = torch.tensor(rows, dtype=torch.float64)
    poses64, joints64 = data[:, :7], data[:, 7:11]
    # The parsed FK must reproduce the project's poses (same arm), in f64.
    p, q = Fk(path, torch.float64)(joints64)
    q = q * torch.where(q[:, 3:] < 0, -1.0, 1.0)
    fk_err = (torch.cat([p, q], 1) - poses64).abs().max().item()
    if fk_err > 1e-9:
        raise SystemExit(f"python FK differs from the project's poses by {fk_err}")

    poses, joints = poses64.float(), joints64.float()
    in_mean, in_std = poses.mean(0), poses.std(0, unbiased=False)
    out_mean, out_std = joints.mean(0), joints.std(0, unbiased=False)
    lower = torch.tensor([j["lower"] for j in revolute])
    upper = torch.tensor([j["upper"] for j in revolute])
    fk = Fk(path, torch.float32)
    n = poses.shape[0]
    result = {"torch": torch.__version__, "threads": torch.get_num_threads(), "batch": args.batch,
              "steps": args.steps, "warmup": args.warmup, "fk_max_abs_err": fk_err, "archs": {}}
    for name, cls in [("original", Original), ("improved", Improved), ("focused", Focused)]:
        net = cls()
        net.train()
        opt = torch.optim.Adam(net.parameters(), lr=1e-3, weight_decay=1e-5)
        order = torch.randperm(n)
        times = []
        for step in range(args.warmup + args.steps):
            start = (step * args.batch) % (n - args.batch)
            t0 = time.perf_counter()
            idx = order[start : start + args.batch]
            x = poses[idx]
            pred = net((x - in_mean) / in_std) * out_std + out_mean
            loss = pose_loss(fk, lower, upper, pred, x)
            opt.zero_grad()
            loss.backward()
            opt.step()
            times.append(time.perf_counter() - t0)
            if not math.isfinite(loss.item()):
                raise SystemExit(f"{name}: non-finite loss at step {step}")
        timed = times[args.warmup :]
        result["archs"][name] = {
            "median_ms": 1e3 * statistics.median(timed),
            "mean_ms": 1e3 * statistics.fmean(timed),
            "final_loss": loss.item(),
        }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
