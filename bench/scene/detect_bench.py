#!/usr/bin/env python3
"""Pose estimation from rendered images (docs/scene-detect.md "Measurement").

  bench/scene/detect_bench.py --ksmc build/cli/ksmc --sensor stereo --count 30 --seed 1 [--keep DIR]

For each scene of `scene synth` (640 x 480, f = 525 px, stereo baseline 0.12 m or RGB-D, exact
poses): a database with procedural textures for its objects (`scene model --from-scene`), the
images (`scene render`), `scene detect`, then per object of the scene that camera 0 sees at
least 30 % of (render.json): found or not, and the pose error of the detection against the true
pose (translation of the box centre in mm, rotation in degrees), both in the sensor frame. With
--eval, the detected scenes get the synthetic scene's labels (mapped through the database
object each detection names; an object whose supporter was not detected is labelled hidden,
since something unseen is under it) and `scene eval` decides them (end to end). Times are wall-clock
seconds of `scene detect` (run under `taskset -c 0` when available: one core).
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def quat_to_r(q):
    w, x, y, z = q
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def pose_of(p):
    r = quat_to_r(p["q_wxyz"]) if "q_wxyz" in p else [p["R"][0:3], p["R"][3:6], p["R"][6:9]]
    return r, p["t"]


def compose(a, b):
    ra, ta = a
    rb, tb = b
    r = [[sum(ra[i][k] * rb[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    t = [sum(ra[i][k] * tb[k] for k in range(3)) + ta[i] for i in range(3)]
    return r, t


def sensor_pose(scene, obj_pose):
    """Object pose in the sensor frame (scene files from ksmc are written in the table frame)."""
    table = pose_of(scene["table"]["T_sensor_table"])
    return compose(table, pose_of(obj_pose))


def errors(a, b):
    ra, ta = a
    rb, tb = b
    dt = math.sqrt(sum((ta[i] - tb[i]) ** 2 for i in range(3))) * 1000
    tr = sum(ra[k][i] * rb[k][i] for i in range(3) for k in range(3))
    ang = math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1) / 2))))
    return dt, ang


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ksmc", default="build/cli/ksmc")
    ap.add_argument("--sensor", default="stereo", choices=["stereo", "rgbd"])
    ap.add_argument("--count", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--min-visible", type=float, default=0.3)
    ap.add_argument("--synth", default="", help="extra `scene synth` options")
    ap.add_argument("--detect", default="", help="extra `scene detect` options")
    ap.add_argument("--eval", action="store_true", help="end to end: label and `scene eval`")
    ap.add_argument("--keep", default="", help="keep the files in this new folder")
    a = ap.parse_args()
    ksmc = os.path.abspath(a.ksmc)
    work = a.keep or tempfile.mkdtemp(prefix="ksmc-detect-bench-")
    os.makedirs(work, exist_ok=True)
    one_core = ["taskset", "-c", "0"] if shutil.which("taskset") else []
    synth = os.path.join(work, "synth")
    run([ksmc, "scene", "synth", "--sensor", a.sensor, "--count", str(a.count), "--seed",
         str(a.seed), "--image-width", "640", "--image-height", "480", "--focal-px", "525",
         "--pose-noise", "0,0", "--keypoint-noise", "0", "-o", synth] + a.synth.split())
    found = missed = 0
    dts, angs, times, detections, unmatched = [], [], [], 0, 0
    eval_dir = os.path.join(work, "eval")
    os.makedirs(eval_dir, exist_ok=True)
    for i in range(a.count):
        name = f"scene_{i:04d}"
        sp = os.path.join(synth, name + ".scene.json")
        truth = json.load(open(sp))
        db = os.path.join(work, name + ".db.yml.gz")
        rdir = os.path.join(work, name + ".render")
        out = os.path.join(work, name + ".detected.scene.json")
        run([ksmc, "scene", "model", "--from-scene", sp, "--procedural", str(a.seed * 1000 + i),
             "-o", db])
        run([ksmc, "scene", "render", sp, "--db", db, "-o", rdir, "--seed", str(i + 1)])
        t0 = time.perf_counter()
        p = subprocess.run(one_core + [ksmc, "scene", "detect", "--calib",
                                       os.path.join(rdir, "calib.json"), "--db", db, "-o", out]
                           + a.detect.split(),
                           capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
        if p.returncode != 0:
            print(f"{name}: detect failed: {p.stderr.strip()}", file=sys.stderr)
            continue
        det = json.load(open(out))
        vis = {o["id"]: o["visible_fraction"] for o in json.load(open(os.path.join(rdir, "render.json")))["objects"]}
        by_truth = {}
        for o in det["objects"]:
            detections += 1
            by_truth.setdefault(o["extra"]["db_object"], []).append(o)
        for o in truth["objects"]:
            if vis.get(o["id"], 0) < a.min_visible:
                continue
            cands = by_truth.get(o["id"], [])
            if not cands:
                missed += 1
                continue
            t_pose = sensor_pose(truth, o["pose"])
            best = min((errors(sensor_pose(det, c["pose"]), t_pose) for c in cands),
                       key=lambda e: e[0])
            found += 1
            dts.append(best[0])
            angs.append(best[1])
        if a.eval:
            # The labels of the synthetic scene, through the database object of each detection
            # (the first detection of an object keeps its labels; others are false estimates).
            gt = truth.get("ground_truth", {})
            first = {}
            for o in det["objects"]:
                first.setdefault(o["extra"]["db_object"], o["id"])
            ids = {o["id"] for o in det["objects"]}
            false_ids = [o["id"] for o in det["objects"]
                         if first[o["extra"]["db_object"]] != o["id"] or o["extra"]["db_object"] in gt.get("false", [])]
            hidden_ids = {first[t] for t in gt.get("hidden", []) if t in first}
            # A supporter that was not detected is a hidden object too: what it carries is
            # labelled hidden (the analysis should find something under it).
            table_id = truth["table"].get("id", "T")
            for s_id, t_id in gt.get("support", []):
                if s_id != table_id and s_id not in first and t_id in first:
                    hidden_ids.add(first[t_id])
            hidden_ids = sorted(hidden_ids)
            support = [[first.get(s, "T" if s == truth["table"].get("id", "T") else None), first.get(t)]
                       for s, t in gt.get("support", [])]
            support = [e for e in support if e[0] is not None and e[1] is not None and e[0] in ids | {"T"}]
            det["ground_truth"] = {"false": false_ids, "hidden": hidden_ids, "support": support}
            unmatched += sum(1 for t in gt.get("false", []) + gt.get("hidden", []) if t not in first)
            json.dump(det, open(os.path.join(eval_dir, name + ".scene.json"), "w"))
    n = found + missed
    print(f"sensor {a.sensor}, {a.count} scenes (seed {a.seed}), objects >= {a.min_visible:.0%} visible: {n}")
    print(f"recall {found}/{n} = {found / max(1, n):.1%}; detections {detections}")
    if dts:
        print(f"translation error mm: median {statistics.median(dts):.2f}, mean {statistics.mean(dts):.2f}, max {max(dts):.2f}")
        print(f"rotation error deg: median {statistics.median(angs):.2f}, mean {statistics.mean(angs):.2f}, max {max(angs):.2f}")
    if times:
        print(f"scene detect wall s (one core): median {statistics.median(times):.3f}, max {max(times):.3f}")
    if a.eval:
        r = subprocess.run([ksmc, "scene", "eval", eval_dir, "-r",
                            os.path.join(os.path.dirname(__file__), "..", "..", "rules", "tabletop.mln")],
                           capture_output=True, text=True)
        print(r.stdout, end="")
        if r.returncode != 0:
            print(r.stderr, file=sys.stderr)
        if unmatched:
            print(f"labelled objects with no detection: {unmatched}")
    if not a.keep:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
