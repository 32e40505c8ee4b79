#!/usr/bin/env python3
"""How deep do a robot's cubes really go into the rough ground? The fidelity check's contact
depth is what ODE's heightfield collider reports; this measures the geometry itself: every
cube corner of every recorded step against the terrain's surface (the two triangles of each
grid cell that ODE collides with, Terrain::height_at), for trial 0 of several trial seeds.

    PYTHONPATH=build/python python3 papers/quality-diversity/penetration.py ROBOT [--seeds 8]

Prints per trial the reported deepest contact and the deepest corner (cube edges), and
whether the cubes' geometry agrees with the collider's figure."""
import argparse

import numpy as np

import adam

CORNERS = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])


def rotate(q, v):
    """Rotates the rows of v by the unit quaternion q = (w, x, y, z)."""
    w, u = q[0], q[1:]
    return v + 2 * np.cross(u, np.cross(u, v) + w * v)


def compose(a, b):
    """Pose a * pose b, poses as x y z qw qx qy qz."""
    p = a[:3] + rotate(a[3:], b[None, :3])[0]
    w1, x1, y1, z1 = a[3:]
    w2, x2, y2, z2 = b[3:]
    q = [w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2]
    return np.concatenate([p, q])


def height_at(terrain, x, y, depth):
    """Terrain::height_at: the cell's two triangles split along its (0,0)-(1,1) diagonal; off
    the grid, the fallback floor at -(H + 1) s (`depth`, docs/simulation.md "Terrains")."""
    n, s, z = terrain["samples"], terrain["spacing_m"], terrain["z"]
    half = 0.5 * (n - 1) * s
    u, v = (x + half) / s, (y + half) / s
    inside = (u >= 0) & (v >= 0) & (u <= n - 1) & (v <= n - 1)
    ix = np.clip(u.astype(int), 0, n - 2)
    iy = np.clip(v.astype(int), 0, n - 2)
    fu, fv = u - ix, v - iy
    z00, z10, z01, z11 = z[iy, ix], z[iy, ix + 1], z[iy + 1, ix], z[iy + 1, ix + 1]
    h = np.where(fu >= fv, z00 + fu * (z10 - z00) + fv * (z11 - z10), z00 + fv * (z01 - z00) + fu * (z11 - z01))
    return np.where(inside, h, -depth), inside


def deepest_corner(r, edge, depth_m):
    """The deepest any cube corner goes below the ground's surface over the recording (m), the
    first time (s) a corner is off the terrain's grid (None: never) and the farthest the head's
    body got from the start (m)."""
    deepest, left, far = 0.0, None, 0.0
    corners = CORNERS * edge
    for t, frame in zip(r.times, r.trajectory):
        far = max(far, float(np.hypot(*(frame[0][:2] - r.trajectory[0][0][:2]))))
        for b, cubes in enumerate(r.body_cubes):
            for c in cubes:
                pose = compose(frame[b], r.cube_local[c])
                world = pose[:3] + rotate(pose[3:], corners)
                h, inside = height_at(r.terrain, world[:, 0], world[:, 1], depth_m)
                deepest = max(deepest, float((h - world[:, 2]).max()))
                if left is None and not inside.all():
                    left = float(t)
    return deepest, left, far


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot")
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--height", type=float, default=0.6, help="the terrain's H (rough:H), cube edges")
    args = ap.parse_args()
    robot = adam.load(args.robot)
    edge = 1.0  # the studies' cube edge (m)
    print(f"{args.robot}: trial 0 of trial seeds {args.first_seed}..{args.first_seed + args.seeds - 1}, "
          "every step recorded; depths in cube edges")
    half = 24.0 * edge  # the grid's half side (src/sim/terrain.cpp: 48 cubes across)
    print(f"  the terrain's grid reaches {half:g} m from the start in x and y; beyond it the floor is at -(H + 1)")
    print("  seed  reported  geometry  off the grid at  farthest  fitness")
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        r = adam.simulate(robot, trials=1, trial_seed=seed, record=True, rate=100)
        depth_m = (args.height + 1) * edge  # the fallback floor's depth
        reported = r.audit["max_penetration_m"] / edge
        geometric, left, far = deepest_corner(r, edge, depth_m)
        off = "never" if left is None else f"{left:.2f} s"
        print(f"  {seed:4d}  {reported:8.3f}  {geometric / edge:8.3f}  {off:>15}  {far:6.1f} m  {r.score:7.2f}"
              f"{'' if r.valid else ' INVALID'}")


if __name__ == "__main__":
    main()
