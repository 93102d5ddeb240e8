#!/usr/bin/env python3
"""Wall time of `scene detect` on the scenes of a kept bench folder (docs/scene-detect.md).

  bench/scene/detect_time.py DIR [--ksmc build/cli/ksmc] [--repeat 1] [--detect "OPTIONS"]

DIR is a folder kept by `detect_bench.py --keep DIR` (scene_NNNN.render/ and scene_NNNN.db.*). Every
scene is detected `--repeat` times under `taskset -c 0` (one core), one after the other, so that
nothing of the bench's own work (synth, model, render, eval) runs beside it. Prints the median and
maximum wall time, the median of every step `--timing` reports, and the slowest scenes.
"""
import argparse
import glob
import os
import re
import shutil
import statistics
import subprocess
import tempfile
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--ksmc", default="build/cli/ksmc")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--detect", default="", help="extra `scene detect` options")
    a = ap.parse_args()
    one_core = ["taskset", "-c", "0"] if shutil.which("taskset") else []
    walls, steps = [], {}
    per_scene = []
    renders = sorted(glob.glob(os.path.join(a.dir, "scene_*.render")))
    if not renders:
        raise SystemExit(f"{a.dir}: no scene_*.render folders (keep one with detect_bench.py --keep)")
    with tempfile.TemporaryDirectory() as tmp:
        for r in renders:
            name = os.path.basename(r)[: -len(".render")]
            dbs = glob.glob(os.path.join(a.dir, name + ".db.*"))
            if not dbs:
                continue
            for k in range(a.repeat):
                out = os.path.join(tmp, f"{name}-{k}.scene.json")
                cmd = one_core + [a.ksmc, "scene", "detect", "--calib", os.path.join(r, "calib.json"),
                                  "--db", dbs[0], "-o", out, "--timing"] + a.detect.split()
                t0 = time.perf_counter()
                p = subprocess.run(cmd, capture_output=True, text=True)
                wall = time.perf_counter() - t0
                if p.returncode != 0:
                    raise SystemExit(f"{name}: scene detect failed: {p.stderr.strip()}")
                walls.append(wall)
                per_scene.append((wall, name))
                for step, sec in re.findall(r"(?:timing: |, )([a-z ()]+?) ([0-9.]+) s", p.stderr):
                    steps.setdefault(step.strip(), []).append(float(sec))
    print(f"{len(walls)} runs of scene detect (one core): wall median {statistics.median(walls):.3f} s, "
          f"max {max(walls):.3f} s; over 1 s: {sum(w > 1 for w in walls)}")
    print("step medians: " + ", ".join(f"{k} {statistics.median(v):.3f} s" for k, v in steps.items()))
    print("slowest: " + ", ".join(f"{n} {w:.3f} s" for w, n in sorted(per_scene, reverse=True)[:5]))


if __name__ == "__main__":
    main()
