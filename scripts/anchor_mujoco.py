#!/usr/bin/env python3
"""MuJoCo anchor for the physics step rate: the same arm (this project's URDF, fingers welded as in
our simulator), the same scene (`iknet-bench scene --json`), the same step (dt = 1/240 s, servo
position actuators with our stiffness, damping and torque limit, gravity, arm–obstacle and
non-adjacent self contacts), held at the scene's start joints as `benchmarks/physics_step.rs` does.

Prints one JSON line: {"engine": "mujoco", "version": ..., "steps_per_s": ..., ...}.
Usage: anchor_mujoco.py URDF SCENE.json [--steps N] [--repeats R]
"""
import argparse
import json
import sys
import time

import mujoco


def build(urdf, scene, dt, stiffness, damping, torque):
    spec = mujoco.MjSpec.from_file(urdf)
    spec.option.timestep = dt
    # Explicit Euler cannot hold a 2000 N·m/rad servo on these light links (drifts 0.6 rad);
    # implicitfast, MuJoCo's recommendation for stiff actuators, holds it within 0.3 mrad.
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # Our simulator welds the fingers to link5 (README, known limitations): do the same.
    for e in list(spec.equalities):  # the URDF's finger mimic
        spec.delete(e)
    for j in list(spec.joints):
        if j.name.startswith("gripper"):
            spec.delete(j)
    for k in ("joint1", "joint2", "joint3", "joint4"):
        act = spec.add_actuator()
        act.name = k
        act.target = k
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        # Position servo: force = kp (ctrl - q) - kv q̇, clipped at the torque limit.
        act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        act.gainprm[0] = stiffness
        act.biasprm[0:3] = [0.0, -stiffness, -damping]
        act.forcelimited = True
        act.forcerange = [-torque, torque]
    for i, ob in enumerate(scene["obstacles"]):
        body = spec.worldbody.add_body()
        body.name = f"obstacle{i}"
        body.mocap = True
        body.pos = ob["base"]
        geom = body.add_geom()
        shape = ob["shape"]
        if shape["kind"] == "box":
            geom.type = mujoco.mjtGeom.mjGEOM_BOX
            geom.size = shape["half_extents"]
        elif shape["kind"] == "sphere":
            geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
            geom.size = [shape["radius"], 0, 0]
        elif shape["kind"] == "capsule":
            geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE
            geom.size = [shape["radius"], shape["half_height"], 0]
        else:
            sys.exit(f"{ob}: unknown obstacle shape {shape['kind']!r}")
    return spec.compile()


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("urdf")
    p.add_argument("scene")
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--dt", type=float, default=1.0 / 240.0)
    p.add_argument("--stiffness", type=float, default=2000.0)
    p.add_argument("--damping", type=float, default=10.0)
    p.add_argument("--torque", type=float, default=4.1)
    a = p.parse_args()
    scene = json.load(open(a.scene))
    model = build(a.urdf, scene, a.dt, a.stiffness, a.damping, a.torque)
    data = mujoco.MjData(model)
    q0 = scene["start_joints"]
    rates = []
    for _ in range(a.repeats):
        mujoco.mj_resetData(model, data)
        data.qpos[:4] = q0
        data.ctrl[:4] = q0
        mujoco.mj_forward(model, data)
        t0 = time.perf_counter()
        for _ in range(a.steps):
            mujoco.mj_step(model, data)
        rates.append(a.steps / (time.perf_counter() - t0))
    rates.sort()
    drift = max(abs(data.qpos[k] - q0[k]) for k in range(4))
    print(json.dumps({
        "engine": "mujoco",
        "version": mujoco.__version__,
        "scene": f"{scene['suite']} seed {scene['seed']} index {scene['index']}",
        "obstacles": len(scene["obstacles"]),
        "dof": int(model.nv),
        "steps_per_s": rates[len(rates) // 2],
        "steps_per_s_runs": [round(r) for r in rates],
        "hold_drift_rad": drift,
    }))


if __name__ == "__main__":
    main()
