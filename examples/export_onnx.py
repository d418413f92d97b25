#!/usr/bin/env python3
"""Train a plain PyTorch MLP IK for any arm and export the ONNX model iknet-bench takes.

    cargo run --release -- --robot so101 dataset generate --samples 60000 --seed 1 --out so101.csv
    python3 examples/export_onnx.py so101.csv so101_mlp.onnx --epochs 40
    cargo run --release -- --robot so101 eval --model so101_mlp.onnx --data held_out.csv
    cargo run --release -- --robot so101 bench --quick --solvers reference,dls,so101_mlp.onnx

The harness's model contract (checked when the model loads, with an error naming the file):
- input  `[N, 7]` float32: x, y, z (metres, in the robot's base frame), then the tool
  orientation as a unit quaternion qx, qy, qz, qw with qw >= 0 (the harness canonicalises);
- output `[N, J]` float32: the J joint angles (radians) in the URDF's chain order, i.e. the
  joint columns of the dataset file after x..qw;
- a symbolic batch dimension (or a fixed one; the harness then feeds that batch size).

Any normalisation lives inside the exported graph, so the file alone is the model. Replace the
training loop with your own model: only the export at the end matters to the harness.
"""
import argparse
import csv
import time
import warnings

import torch
from torch import nn

POSE = ["x", "y", "z", "qx", "qy", "qz", "qw"]


def read_dataset(path):
    """Poses [N, 7] and joints [N, J] from a `dataset generate` file, with the joint names."""
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        if header[:7] != POSE:
            raise SystemExit(f"{path}: the first columns must be {','.join(POSE)}, got {header[:7]}")
        values = [[float(v) for v in row] for row in rows]
    data = torch.tensor(values, dtype=torch.float32)
    return data[:, :7], data[:, 7:], header[7:]


class NormalisedMlp(nn.Module):
    """Standardised input → MLP (ReLU) → de-standardised joints."""

    def __init__(self, poses, joints, width, depth):
        super().__init__()
        self.register_buffer("x_mean", poses.mean(0))
        self.register_buffer("x_std", poses.std(0).clamp_min(1e-6))
        self.register_buffer("y_mean", joints.mean(0))
        self.register_buffer("y_std", joints.std(0).clamp_min(1e-6))
        layers, inputs = [], poses.shape[1]
        for _ in range(depth):
            layers += [nn.Linear(inputs, width), nn.ReLU()]
            inputs = width
        layers.append(nn.Linear(inputs, joints.shape[1]))
        self.mlp = nn.Sequential(*layers)

    def forward(self, poses):
        z = self.mlp((poses - self.x_mean) / self.x_std)
        return z * self.y_std + self.y_mean


def train(model, poses, joints, epochs, batch, seed):
    """Joint-space MSE with Adam, `epochs` passes over the data in seeded order."""
    generator = torch.Generator().manual_seed(seed)
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    target = (joints - model.y_mean) / model.y_std
    for epoch in range(1, epochs + 1):
        for idx in torch.randperm(len(poses), generator=generator).split(batch):
            z = model.mlp((poses[idx] - model.x_mean) / model.x_std)
            loss = ((z - target[idx]) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
        print(f"epoch {epoch}: loss {loss.item():.5f}", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("data", help="a `dataset generate` CSV of the arm (x..qw, then the joints)")
    ap.add_argument("out", help="the ONNX file to write")
    ap.add_argument("--epochs", type=int, default=40)
    ap.add_argument("--width", type=int, default=256)
    ap.add_argument("--depth", type=int, default=3, help="hidden layers")
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()
    torch.manual_seed(a.seed)
    torch.set_num_threads(a.threads)
    poses, joints, names = read_dataset(a.data)
    model = NormalisedMlp(poses, joints, a.width, a.depth)
    start = time.monotonic()
    train(model, poses, joints, a.epochs, a.batch, a.seed)
    model.eval()
    # The TorchScript-based exporter writes the plain graph tract loads; silence its notice.
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    torch.onnx.export(
        model,
        (poses[:1],),
        a.out,
        input_names=["pose"],
        output_names=["joints"],
        dynamic_axes={"pose": {0: "batch"}, "joints": {0: "batch"}},
        dynamo=False,
    )
    print(
        f"wrote {a.out}: {len(poses)} poses, {a.epochs} epochs in {time.monotonic() - start:.0f} s,"
        f" joints {','.join(names)}"
    )


if __name__ == "__main__":
    main()
