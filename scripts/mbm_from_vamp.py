#!/usr/bin/env python3
"""MotionBenchMaker problems from VAMP's archives, in the problem format of `splice plan`.

VAMP (KavrakiLab/vamp, commit f6de6a7) ships the MotionBenchMaker problems of each robot as
MoveIt planning-scene and motion-plan-request YAML files in `resources/<robot>/problems.tar.bz2`:
7 families x 100 problems for the Panda, the UR5 and the Fetch. The shared `problems/mbm/` folder holds 10
Panda problems per family, converted by the same rule as here (this script reproduces those 70
files to 1e-16); the other 630, and the UR5's and the Fetch's 700, are problems nothing in
this project was built or tuned on. `hybrid/examples/mbm_stats.rs` plans them.

    git clone https://github.com/KavrakiLab/vamp && git -C vamp checkout f6de6a7
    tar xjf vamp/resources/panda/problems.tar.bz2 -C /tmp/vamp-panda
    python3 scripts/mbm_from_vamp.py /tmp/vamp-panda/problems /tmp/mbm700 panda
    cargo run --release -p splice-hybrid --example mbm_stats -- /tmp/mbm700 10

For the UR5 or the Fetch, extract `resources/<robot>/problems.tar.bz2` the same way, run with
`ur5` or `fetch`, and copy `resources/<robot>/<robot>_spherized.urdf` into the output folder:
the files name it as their body, and `splice plan` loads it from the problem's folder. The UR5
has 40 spheres (its Robotiq hand hangs from the wrist by fixed joints, so the chain ends at
`wrist_3_link` without a tip), the Fetch 111 (torso lift and 7 arm joints; its head is fixed in
VAMP's URDF, so the chain runs through every movable joint without a tip either). Their
self-collision rule is the loader's default, every pair of bodies that are not neighbours
along the chain. VAMP's rule comes from each robot's SRDF, link pair by link pair: for the UR5
it checks the same 15 body pairs (with fewer sphere pairs between the wrist's first link and
the hand); for the Fetch it skips the torso lift against the shoulder lift, which the default
rule checks, and checks some neighbours, which it skips. So the Fetch files are a test of the
checker on 8 joints, a prismatic one and 111 spheres, not a comparison with VAMP.

Scene: each collision object's first primitive at `pose * primitive_pose` (boxes by half
extents, cylinders by radius and half height about their local z, spheres by radius), in the
robot base frame. Request: the start state's joint values and the first goal's joint
constraints, in the robot's joint order. `max_step` 1/32 rad (VAMP's 32 states per unit of
joint-space distance), `resolution` = max_step / extent of the joint box. Needs PyYAML.
"""
import glob
import json
import math
import os
import re
import sys

import yaml

ROBOTS = {
    "panda": {
        "joints": [f"panda_joint{i}" for i in range(1, 8)],
        "lower": [-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671],
        "upper": [2.9671, 1.8326, 2.9671, 0.0873, 2.9671, 3.8223, 2.9671],
        "model": "MotionBenchMaker Panda, 59 collision spheres (panda_spherized.urdf), "
        "fingers 6.5 cm apart",
        "spheres": 59,
    },
    "ur5": {
        "joints": ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                   "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"],
        "lower": [-3.14159265] * 6,
        "upper": [3.14159265] * 6,
        "model": "VAMP's UR5 with a Robotiq 85 hand, 40 collision spheres (ur5_spherized.urdf)",
        "spheres": 40,
    },
    "fetch": {
        "joints": ["torso_lift_joint", "shoulder_pan_joint", "shoulder_lift_joint",
                   "upperarm_roll_joint", "elbow_flex_joint", "forearm_roll_joint",
                   "wrist_flex_joint", "wrist_roll_joint"],
        # The roll joints are continuous on the Fetch; VAMP's URDF bounds them at ±3.14159,
        # and MBM puts a fifth of the goals at ±π exactly, just outside.
        "lower": [0.0, -1.6056, -1.221, -math.pi, -2.251, -math.pi, -2.16, -math.pi],
        "upper": [0.38615, 1.6056, 1.518, math.pi, 2.251, math.pi, 2.16, math.pi],
        "model": "VAMP's Fetch (torso and arm), 111 collision spheres (fetch_spherized.urdf)",
        "spheres": 111,
    },
}

LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def quat_mul(a, b):
    """Product of two quaternions (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz]


def quat_rotate(q, v):
    """v turned by the unit quaternion q (x, y, z, w)."""
    x, y, z, w = q

    def cross(a, b):
        return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

    t = [2 * c for c in cross([x, y, z], v)]
    u = cross([x, y, z], t)
    return [v[i] + w * t[i] + u[i] for i in range(3)]


def pose(p):
    return [float(c) for c in p["position"]], [float(c) for c in p["orientation"]]


def compose(a, b):
    (pa, qa), (pb, qb) = a, b
    r = quat_rotate(qa, pb)
    return [pa[i] + r[i] for i in range(3)], quat_mul(qa, qb)


def obstacles(scene):
    out = []
    for co in scene["world"]["collision_objects"]:
        base = pose(co["pose"]) if "pose" in co else ([0.0] * 3, [0.0, 0.0, 0.0, 1.0])
        prim = co["primitives"][0]
        p, q = compose(base, pose(co["primitive_poses"][0]))
        n = math.sqrt(sum(c * c for c in q))
        q = [c / n for c in q]
        d = prim["dimensions"]
        if prim["type"] == "box":
            shape = {"box": {"half_extents": [x / 2 for x in d]}}
        elif prim["type"] == "cylinder":
            shape = {"cylinder": {"radius": d[1], "half_height": d[0] / 2}}
        elif prim["type"] == "sphere":
            shape = {"sphere": {"radius": d[0]}}
        else:
            raise SystemExit(f"{co['id']}: unknown primitive type {prim['type']}")
        out.append({"name": co["id"], "shape": shape, "position": p, "quaternion_xyzw": q})
    return out


def endpoints(request, joints):
    js = request["start_state"]["joint_state"]
    start = [float(js["position"][js["name"].index(j)]) for j in joints]
    goal = {c["joint_name"]: float(c["position"])
            for c in request["goal_constraints"][0]["joint_constraints"]}
    return start, [goal[j] for j in joints]


def main():
    if len(sys.argv) != 4 or sys.argv[3] not in ROBOTS:
        raise SystemExit(f"usage: {sys.argv[0]} PROBLEMS_DIR OUT_DIR {{{','.join(ROBOTS)}}}")
    src, dst, name = sys.argv[1:]
    robot = ROBOTS[name]
    joints, lower, upper = robot["joints"], robot["lower"], robot["upper"]
    extent = math.sqrt(sum((u - l) ** 2 for l, u in zip(lower, upper)))
    os.makedirs(dst, exist_ok=True)
    count = 0
    for family_dir in sorted(glob.glob(os.path.join(src, f"*_{name}"))):
        family = os.path.basename(family_dir)
        for scene_path in sorted(glob.glob(os.path.join(family_dir, "scene*.yaml"))):
            index = int(re.findall(r"\d+", os.path.basename(scene_path))[0])
            with open(scene_path) as f:
                scene = yaml.load(f, Loader=LOADER)
            with open(os.path.join(family_dir, f"request{index:04d}.yaml")) as f:
                request = yaml.load(f, Loader=LOADER)
            start, goal = endpoints(request, joints)
            problem = f"mbm_{family}_{index:04d}"
            doc = {
                "format": "rrtc-bench-problem", "format_version": 1, "name": problem,
                "kind": "robot", "dimension": len(joints),
                "robot": {"name": name, "dof": len(joints), "model": robot["model"],
                          "joint_names": joints, "n_spheres": robot["spheres"],
                          "lower": lower, "upper": upper},
                "bounds": {"lower": lower, "upper": upper},
                "scene": {"obstacles": obstacles(scene)},
                "start": start, "goal": goal,
                "resolution": (1 / 32) / extent, "extent": extent, "max_step": 1 / 32,
                "source": f"MotionBenchMaker (via KavrakiLab/vamp "
                          f"resources/{name}/problems.tar.bz2 at f6de6a7), {family} problem "
                          f"{index:04d}",
            }
            with open(os.path.join(dst, f"{problem}.json"), "w") as f:
                json.dump(doc, f, indent=1)
            count += 1
    print(f"{count} problems written to {dst}")


if __name__ == "__main__":
    main()
