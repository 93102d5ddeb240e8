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
import random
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


def inverse(p):
    r, t = p
    rt = [[r[j][i] for j in range(3)] for i in range(3)]
    return rt, [-sum(rt[i][k] * t[k] for k in range(3)) for i in range(3)]


def camera_from_sensor(cam):
    if "T_sensor_camera" in cam:
        return inverse(pose_of(cam["T_sensor_camera"]))
    return [[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0, 0, 0]


def project(cam, sensor_from_x, point):
    """Pixel of a point of frame x in camera `cam` (pinhole, no distortion)."""
    r, t = compose(camera_from_sensor(cam), sensor_from_x)
    c = [sum(r[i][k] * point[k] for k in range(3)) + t[i] for i in range(3)]
    k = cam["K"]
    return (k[0] * c[0] / c[2] + k[2], k[4] * c[1] / c[2] + k[5]), c[2]


def pixel_size(cam, sensor_pose_obj, h):
    """Square root of the area of the box's bounding rectangle in the image, pixels."""
    pts = [project(cam, sensor_pose_obj, (sx * h[0], sy * h[1], sz * h[2]))[0]
           for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return math.sqrt((max(xs) - min(xs)) * (max(ys) - min(ys)))


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def rot_axis(axis, a):
    x, y, z = axis
    c, s = math.cos(a), math.sin(a)
    C = 1 - c
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]


def add_twin(truth, rng):
    """Adds a copy of a box that stands on the table (same size; class = the original's id, so
    that `scene render` draws it with that database object's textures) at a free place on the
    table in view of camera 0, resting on the table. Returns its id, or None."""
    gt = truth.setdefault("ground_truth", {"false": [], "hidden": [], "support": []})
    bad = set(gt.get("false", [])) | set(gt.get("hidden", []))
    on_table = [t for s, t in gt.get("support", []) if s == truth["table"].get("id", "T")]
    cands = [o for o in truth["objects"] if o["id"] in on_table and o["id"] not in bad
             and pose_of(o["pose"])[0][2][2] > 0.999]
    if not cands:
        return None
    a = rng.choice(cands)
    t_a = pose_of(a["pose"])[1]
    spot = free_spot(truth, truth["objects"], t_a, math.hypot(a["half_extents"][0], a["half_extents"][1]), rng)
    if spot is not None:
        r = rot_z(rng.uniform(-math.pi, math.pi))
        pose = {"R": [v for row in r for v in row], "t": [spot[0], spot[1], t_a[2]]}
        twin = json.loads(json.dumps(a))
        twin["id"] = str(1 + max(int(o["id"]) for o in truth["objects"] if o["id"].isdigit()))
        twin["class"] = a["id"]
        twin["pose"] = pose
        twin.pop("keypoints", None)
        truth["objects"].append(twin)
        gt.setdefault("support", []).append([truth["table"].get("id", "T"), twin["id"]])
        return twin["id"]
    return None


def free_spot(scene, objects, near, radius, rng):
    """A table-frame (x, y) 8-30 cm from `near`, on the table, clear of `objects`' footprints by
    1 cm, whose point at the table top camera 0 sees 40 px inside the image; or None."""
    th = scene["table"]["half_extents"]
    cam = scene["cameras"][0]
    for _ in range(200):
        d, phi = rng.uniform(0.08, 0.3), rng.uniform(0, 2 * math.pi)
        x, y = near[0] + d * math.cos(phi), near[1] + d * math.sin(phi)
        if abs(x) > th[0] - radius or abs(y) > th[1] - radius:
            continue
        if any(math.hypot(x - pose_of(o["pose"])[1][0], y - pose_of(o["pose"])[1][1])
               < radius + math.hypot(o["half_extents"][0], o["half_extents"][1]) + 0.01
               for o in objects):
            continue
        (u, v), z = project(cam, sensor_pose(scene, {"R": [1, 0, 0, 0, 1, 0, 0, 0, 1], "t": [x, y, 0]}),
                            (0, 0, 0))
        if z > 0 and 40 < u < cam["width"] - 40 and 40 < v < cam["height"] - 40:
            return x, y
    return None


def plant_wrong_detection(det, rng):
    """Adds to a detected scene a copy of one of its detections at a free place on the table,
    where it cannot be: sunk into the table by 40-60 % of its height, or tilted by 20-35 degrees
    about a horizontal axis and cutting into the table by 15-30 % of its height; its keypoints are those of the copy
    reprojected into every camera (a consistent, wrong detection). Returns its id, or None."""
    if not det["objects"]:
        return None
    d = rng.choice(det["objects"])
    r, t = pose_of(d["pose"])
    h = d["half_extents"]
    spot = free_spot(det, det["objects"], t, math.hypot(h[0], h[1]), rng)
    if spot is None:
        return None
    if rng.random() < 0.5:
        sink = rng.uniform(0.4, 0.6)
    else:
        phi = rng.uniform(0, 2 * math.pi)
        rt = rot_axis((math.cos(phi), math.sin(phi), 0), math.radians(rng.uniform(20, 35)))
        r = [[sum(rt[i][k] * r[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
        sink = rng.uniform(0.15, 0.3)
    lowest = min(sum(r[2][k] * s[k] * h[k] for k in range(3))
                 for s in [(sx, sy, sz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    height = -lowest  # from the centre down to the lowest corner
    # The lowest corner `sink` x twice that below the table top (the box's height is 2 x height).
    t = [spot[0], spot[1], height * (1 - 2 * sink)]
    p = json.loads(json.dumps(d))
    p["id"] = str(1 + max(int(o["id"]) for o in det["objects"] if o["id"].isdigit()))
    p["pose"] = {"R": [v for row in r for v in row], "t": t}
    p["hypotheses"] = []
    p["extra"] = {"db_object": d["extra"]["db_object"], "planted": True}
    sensor = compose(pose_of(det["table"]["T_sensor_table"]), (r, t))
    kp = p.get("keypoints", {})
    model = kp.get("model", [])
    views = {c["id"]: [] for c in det["cameras"]}
    depth = []
    keep = []
    for m in model:
        px = [project(c, sensor, m) for c in det["cameras"]]
        if all(z > 0 and 0 <= u < c["width"] and 0 <= v < c["height"]
               for ((u, v), z), c in zip(px, det["cameras"])):
            keep.append(m)
            for ((u, v), z), c in zip(px, det["cameras"]):
                views[c["id"]].append([u, v])
            depth.append(px[0][1])
    if len(keep) < 3:
        return None
    p["keypoints"] = {"model": keep, "views": views}
    if "depth_m" in kp:
        p["keypoints"]["depth_m"] = depth
    det["objects"].append(p)
    return p["id"]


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
    ap.add_argument("--camera", default="640,480,525",
                    help="the synthetic scenes' camera: width,height,focal length (pixels)")
    ap.add_argument("--detect", default="", help="extra `scene detect` options")
    ap.add_argument("--model", default="", help="extra `scene model` options (the database)")
    ap.add_argument("--eval", action="store_true", help="end to end: label and `scene eval`")
    ap.add_argument("--twins", action="store_true",
                    help="add to each scene a second box with the textures of one on the table")
    ap.add_argument("--plant", action="store_true",
                    help="with --eval: add to each detected scene a wrong detection (a detected "
                         "box sunk into the table or tilted into it), labelled false")
    ap.add_argument("--debug", action="store_true",
                    help="scene detect --debug into <keep>/<scene>.debug (times include it)")
    ap.add_argument("--misses", action="store_true", help="list every missed object")
    ap.add_argument("--keep", default="", help="keep the files in this new folder")
    a = ap.parse_args()
    ksmc = os.path.abspath(a.ksmc)
    work = a.keep or tempfile.mkdtemp(prefix="ksmc-detect-bench-")
    os.makedirs(work, exist_ok=True)
    one_core = ["taskset", "-c", "0"] if shutil.which("taskset") else []
    synth = os.path.join(work, "synth")
    width, height, focal = a.camera.split(",")
    run([ksmc, "scene", "synth", "--sensor", a.sensor, "--count", str(a.count), "--seed",
         str(a.seed), "--image-width", width, "--image-height", height, "--focal-px", focal,
         "--pose-noise", "0,0", "--keypoint-noise", "0", "-o", synth] + a.synth.split())
    found = missed = 0
    dts, angs, times, detections, unmatched = [], [], [], 0, 0
    misses = []
    twins = plants = 0
    right_dets, wrong_dets = [], []
    eval_dir = os.path.join(work, "eval")
    os.makedirs(eval_dir, exist_ok=True)
    for i in range(a.count):
        name = f"scene_{i:04d}"
        sp = os.path.join(synth, name + ".scene.json")
        truth = json.load(open(sp))
        db = os.path.join(work, name + ".db.ksdb")
        rdir = os.path.join(work, name + ".render")
        out = os.path.join(work, name + ".detected.scene.json")
        rng = random.Random(a.seed * 7919 + i)
        run([ksmc, "scene", "model", "--from-scene", sp, "--procedural", str(a.seed * 1000 + i),
             "-o", db] + a.model.split())
        render_scene = sp
        if a.twins:
            # The same texture on two boxes: a second box like one on the table, elsewhere on
            # it, drawn with the first one's textures (its class names that database object).
            twin = add_twin(truth, rng)
            if twin is not None:
                twins += 1
                render_scene = os.path.join(work, name + ".twin.scene.json")
                json.dump(truth, open(render_scene, "w"))
        run([ksmc, "scene", "render", render_scene, "--db", db, "-o", rdir, "--seed", str(i + 1)])
        t0 = time.perf_counter()
        p = subprocess.run(one_core + [ksmc, "scene", "detect", "--calib",
                                       os.path.join(rdir, "calib.json"), "--db", db, "-o", out]
                           + a.detect.split()
                           + (["--debug", os.path.join(work, name + ".debug")] if a.debug else []),
                           capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
        if p.returncode != 0:
            print(f"{name}: detect failed: {p.stderr.strip()}", file=sys.stderr)
            continue
        det = json.load(open(out))
        rendered = json.load(open(os.path.join(rdir, "render.json")))["objects"]
        vis = {o["id"]: o["visible_fraction"] for o in rendered}
        db_of = {o["id"]: o["db_object"] for o in rendered}
        detections += len(det["objects"])
        # Each detection is the object of the truth with its database object and the nearest
        # centre within 5 cm (greedy, nearest first); the rest are false estimates.
        pairs = []
        for d in det["objects"]:
            for o in truth["objects"]:
                if db_of.get(o["id"]) == d["extra"]["db_object"]:
                    e = errors(sensor_pose(det, d["pose"]), sensor_pose(truth, o["pose"]))
                    if e[0] < 50:
                        pairs.append((e, d["id"], o["id"]))
        pairs.sort()
        of_truth, of_det, err_of = {}, {}, {}
        for e, d_id, t_id in pairs:
            if d_id in of_det or t_id in of_truth:
                continue
            of_det[d_id], of_truth[t_id], err_of[t_id] = t_id, d_id, e
        for d in det["objects"]:
            (right_dets if d["id"] in of_det else wrong_dets).append(
                (d["extra"]["inliers"], d.get("score", 0), name, d["id"]))
        for o in truth["objects"]:
            if vis.get(o["id"], 0) < a.min_visible:
                continue
            if o["id"] not in of_truth:
                missed += 1
                st = det.get("provenance", {}).get("match_stats_per_object", {}).get(
                    db_of.get(o["id"], o["id"]), {})
                px = pixel_size(truth["cameras"][0], sensor_pose(truth, o["pose"]), o["half_extents"])
                misses.append((name, o["id"], vis[o["id"]], px, st.get("database_matches", 0),
                               st.get("stereo_consistent", 0), st.get("best_seed_cluster", 0),
                               st.get("best_guided", 0)))
                continue
            found += 1
            dts.append(err_of[o["id"]][0])
            angs.append(err_of[o["id"]][1])
        if a.eval:
            planted = plant_wrong_detection(det, rng) if a.plant else None
            if planted is not None:
                plants += 1
            # The labels of the synthetic scene, through the detections' truth objects.
            gt = truth.get("ground_truth", {})
            ids = {o["id"] for o in det["objects"]}
            false_ids = [o["id"] for o in det["objects"]
                         if o["id"] not in of_det or of_det[o["id"]] in gt.get("false", [])]
            hidden_ids = {of_truth[t] for t in gt.get("hidden", []) if t in of_truth}
            # A supporter that was not detected is a hidden object too: what it carries is
            # labelled hidden (the analysis should find something under it).
            table_id = truth["table"].get("id", "T")
            for s_id, t_id in gt.get("support", []):
                if s_id != table_id and s_id not in of_truth and t_id in of_truth:
                    hidden_ids.add(of_truth[t_id])
            hidden_ids = sorted(hidden_ids)
            support = [[of_truth.get(s, "T" if s == table_id else None), of_truth.get(t)]
                       for s, t in gt.get("support", [])]
            support = [e for e in support if e[0] is not None and e[1] is not None and e[0] in ids | {"T"}]
            det["ground_truth"] = {"false": false_ids, "hidden": hidden_ids, "support": support}
            unmatched += sum(1 for t in gt.get("false", []) + gt.get("hidden", []) if t not in of_truth)
            json.dump(det, open(os.path.join(eval_dir, name + ".scene.json"), "w"))
    n = found + missed
    print(f"sensor {a.sensor}, {a.count} scenes (seed {a.seed}), objects >= {a.min_visible:.0%} visible: {n}")
    print(f"recall {found}/{n} = {found / max(1, n):.1%}; detections {detections}")
    print(f"detections at no object of the scene (5 cm): {len(wrong_dets)}")
    if a.misses:
        for w in wrong_dets:
            print(f"  {w[2]} detection {w[3]}: {w[0]} inliers, score {w[1]:.2f}")
        low = sorted(right_dets)[:5]
        print("  right detections with the fewest inliers: "
              + ", ".join(f"{r[0]} (score {r[1]:.2f})" for r in low))
    if twins or plants:
        print(f"scenes with a twin box: {twins}; with a planted wrong detection: {plants}")
    if misses and a.misses:
        print("missed objects: scene, id, visible, px size, database matches, stereo-consistent, "
              "best seed cluster, best after guided matching")
        for m in misses:
            print(f"  {m[0]} {m[1]:>3} {m[2]:5.2f} {m[3]:6.1f} {m[4]:4d} {m[5]:4d} {m[6]:4d} {m[7]:4d}")
    if misses:
        def bucket(label, pred):
            k = sum(1 for m in misses if pred(m))
            print(f"  {label}: {k}")
        print(f"missed {len(misses)}, by where they stop:")
        bucket("no stereo-consistent database match", lambda m: m[5] == 0)
        bucket("1-3 stereo-consistent matches", lambda m: 1 <= m[5] <= 3)
        bucket(">= 4 matches but no seed cluster of >= 4", lambda m: m[5] >= 4 and m[6] < 4)
        bucket("a seed cluster, too few inliers after guided matching", lambda m: m[6] >= 4)
        bucket("visible < 50 %", lambda m: m[2] < 0.5)
        bucket("box < 40 px", lambda m: m[3] < 40)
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
