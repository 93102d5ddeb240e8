#!/usr/bin/env python3
"""Where the rotation error of `scene detect`'s poses comes from (docs/scene-detect.md "Final pose
refinement"). Reads a folder kept by detect_bench.py (--keep DIR) and, for every detection mapped
to a true object (the bench's rule: same database object, nearest centre within 5 cm):

- the inlier keypoints' residuals at the TRUE pose: per view the mean (dx, dy) and RMS in pixels
  (a systematic offset shows as a mean far from 0), per RGB-D the mean and RMS depth residual;
- the database points' distance from their face plane (a face point lies on it);
- oracle fits: Gauss-Newton on the same inliers' reprojection (and depth) residuals, started at
  the true pose and at the detected pose, and their rotation / translation errors against the
  truth (the error the sparse inliers allow, whatever the start).

  python3 bench/scene/pose_diag.py DIR [--shift DX,DY]

--shift adds (DX, DY) pixels to every observed keypoint before the fits (to test a suspected
convention offset). Pure Python (no numpy), so slow-ish: a few seconds per scene.
"""
import argparse
import glob
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import detect_bench as bench  # noqa: E402


def rodrigues(w):
    th = math.sqrt(sum(x * x for x in w))
    if th < 1e-15:
        return [[1, -w[2], w[1]], [w[2], 1, -w[0]], [-w[1], w[0], 1]]
    return bench.rot_axis([x / th for x in w], th)


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def perturb(pose, d):
    r, t = pose
    return matmul(r, rodrigues(d[3:6])), [t[i] + d[i] for i in range(3)]


def solve(a, b):
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        if abs(m[c][c]) < 1e-18:
            return None
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                for k in range(c, n + 1):
                    m[r][k] -= f * m[c][k]
    return [m[i][n] / m[i][i] for i in range(n)]


def residuals(det, pose, obs, depth_sigma):
    out = []
    for cam, m, uv in obs["pix"]:
        (u, v), _ = bench.project(cam, pose, m)
        out += [u - uv[0], v - uv[1]]
    for cam, m, z in obs["depth"]:
        _, zc = bench.project(cam, pose, m)
        out.append((zc - z) / depth_sigma(z))
    return out


def gauss_newton(det, start, obs, depth_sigma, iters=15):
    x = start
    r = residuals(det, x, obs, depth_sigma)
    cost = sum(v * v for v in r)
    for _ in range(iters):
        cols = []
        for a in range(6):
            d = [0.0] * 6
            h = 1e-7 if a < 3 else 1e-6
            d[a] = h
            rn = residuals(det, perturb(x, d), obs, depth_sigma)
            cols.append([(rn[k] - r[k]) / h for k in range(len(r))])
        jtj = [[sum(cols[i][k] * cols[j][k] for k in range(len(r))) for j in range(6)]
               for i in range(6)]
        g = [sum(cols[i][k] * r[k] for k in range(len(r))) for i in range(6)]
        step = solve(jtj, [-v for v in g])
        if step is None:
            break
        nx = perturb(x, step)
        nr = residuals(det, nx, obs, depth_sigma)
        nc = sum(v * v for v in nr)
        if nc >= cost:
            break
        x, r, cost = nx, nr, nc
    return x


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--shift", default="0,0")
    a = ap.parse_args()
    shift = [float(v) for v in a.shift.split(",")]
    rows = []
    mean_px = {}
    face_off = []
    pair_res = []
    for out in sorted(glob.glob(os.path.join(a.dir, "scene_*.detected.scene.json"))):
        name = os.path.basename(out).split(".")[0]
        twin = os.path.join(a.dir, name + ".twin.scene.json")
        truth = json.load(open(twin if os.path.exists(twin) else
                               os.path.join(a.dir, "synth", name + ".scene.json")))
        det = json.load(open(out))
        rendered = json.load(open(os.path.join(a.dir, name + ".render", "render.json")))["objects"]
        vis = {o["id"]: o["visible_fraction"] for o in rendered}
        db_of = {o["id"]: o["db_object"] for o in rendered}
        pairs = []
        for d in det["objects"]:
            for o in truth["objects"]:
                if db_of.get(o["id"]) == d["extra"]["db_object"]:
                    e = bench.errors(bench.sensor_pose(det, d["pose"]), bench.sensor_pose(truth, o["pose"]))
                    if e[0] < 50:
                        pairs.append((e, d["id"], o["id"]))
        pairs.sort()
        used_d, used_t = set(), set()
        depth = det.get("depth")
        c0 = depth.get("c0", 0.0005) if depth else 0.0005
        c2 = depth.get("c2", 0.0014) if depth else 0.0014
        depth_sigma = lambda z: c0 + c2 * z * z  # noqa: E731
        for e, d_id, t_id in pairs:
            if d_id in used_d or t_id in used_t:
                continue
            used_d.add(d_id)
            used_t.add(t_id)
            if vis.get(t_id, 0) < 0.3:
                continue
            d = next(o for o in det["objects"] if o["id"] == d_id)
            o = next(o for o in truth["objects"] if o["id"] == t_id)
            true_pose = bench.sensor_pose(truth, o["pose"])
            det_pose = bench.sensor_pose(det, d["pose"])
            kp = d["keypoints"]
            h = d["half_extents"]
            for m in kp["model"]:
                face_off.append(min(abs(abs(m[k]) - h[k]) for k in range(3)) * 1000)
            obs = {"pix": [], "depth": []}
            if len(det["cameras"]) == 2:  # stereo: is a point's error the same in both views?
                c0, c1 = det["cameras"]
                for m, a0, a1 in zip(kp["model"], kp["views"][c0["id"]], kp["views"][c1["id"]]):
                    if a0 is None or a1 is None:
                        continue
                    (u0, v0), _ = bench.project(c0, true_pose, m)
                    (u1, v1), _ = bench.project(c1, true_pose, m)
                    pair_res.append((a0[0] - u0, a0[1] - v0, a1[0] - u1, a1[1] - v1))
            for ci, cam in enumerate(det["cameras"]):
                for m, uv in zip(kp["model"], kp["views"][cam["id"]]):
                    if uv is None:
                        continue
                    (u, v), _ = bench.project(cam, true_pose, m)
                    mean_px.setdefault(ci, []).append((uv[0] - u, uv[1] - v))
                    obs["pix"].append((cam, m, (uv[0] + shift[0], uv[1] + shift[1])))
            if "depth_m" in kp:
                which = depth.get("camera", 0) if depth else 0
                cam = next((c for c in det["cameras"] if c["id"] == which), None) \
                    if isinstance(which, str) else det["cameras"][which]
                for m, z in zip(kp["model"], kp["depth_m"]):
                    if z is not None:
                        _, zc = bench.project(cam, true_pose, m)
                        mean_px.setdefault("depth_mm", []).append(((z - zc) * 1000, 0))
                        obs["depth"].append((cam, m, z))
            from_true = gauss_newton(det, true_pose, obs, depth_sigma)
            from_det = gauss_newton(det, det_pose, obs, depth_sigma)
            rows.append((len(kp["model"]), e, bench.errors(from_true, true_pose),
                         bench.errors(from_det, true_pose), name, d_id))
    for k, v in mean_px.items():
        mx = statistics.mean(p[0] for p in v)
        my = statistics.mean(p[1] for p in v)
        rms = math.sqrt(statistics.mean(p[0] ** 2 + p[1] ** 2 for p in v))
        print(f"residual at the true pose, view {k}: n {len(v)}, mean ({mx:+.3f}, {my:+.3f}), rms {rms:.3f}")
    if pair_res:
        def corr(i, j):
            a, b = [p[i] for p in pair_res], [p[j] for p in pair_res]
            ma, mb = statistics.mean(a), statistics.mean(b)
            cov = statistics.mean((x - ma) * (y - mb) for x, y in zip(a, b))
            return cov / (statistics.pstdev(a) * statistics.pstdev(b))
        diff = math.sqrt(statistics.mean((p[0] - p[2]) ** 2 + (p[1] - p[3]) ** 2 for p in pair_res) / 2)
        print(f"left/right residual correlation of a point: x {corr(0, 2):.2f}, y {corr(1, 3):.2f}; "
              f"rms of (left - right) / sqrt 2: {diff:.3f} px (the part that differs between views)")
    if face_off:
        print(f"database points off their face plane, mm: median {statistics.median(face_off):.4f}, "
              f"max {max(face_off):.4f}")
    print("inliers  detected(mm,deg)  keypoint-fit-from-true(mm,deg)  from-detected(mm,deg)")
    for r in sorted(rows):
        print(f"{r[0]:4d}  {r[1][0]:6.2f} {r[1][1]:5.2f}   {r[2][0]:6.2f} {r[2][1]:5.2f}   "
              f"{r[3][0]:6.2f} {r[3][1]:5.2f}   {r[4]} {r[5]}")
    for lo, hi in ((0, 20), (20, 40), (40, 80), (80, 10 ** 6)):
        b = [r for r in rows if lo <= r[0] < hi]
        if b:
            print(f"detected with {lo}-{hi} inliers: n {len(b)}, median "
                  f"{statistics.median(r[1][0] for r in b):.2f} mm, "
                  f"{statistics.median(r[1][1] for r in b):.2f} deg")
    for label, idx in (("detected", 1), ("keypoints-only fit from the true pose", 2),
                       ("keypoints-only fit from the detected pose", 3)):
        print(f"{label}: median {statistics.median(r[idx][0] for r in rows):.2f} mm, "
              f"{statistics.median(r[idx][1] for r in rows):.2f} deg (n {len(rows)})")


if __name__ == "__main__":
    main()
