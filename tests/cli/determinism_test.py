#!/usr/bin/env python3
"""Same seed and thread count give byte-identical output (README, "Semantics in brief").

    determinism_test.py KSMC

Runs `ksmc infer` (MC-SAT and Gibbs, 2 chains on 1 and on 2 threads, text and JSON) and
`ksmc scene analyze` (stdout, the JSON report, the scene graph) twice each with the same seed
and compares the outputs byte for byte. The default outputs must hold no timing at all; the JSON
outputs hold wall-clock fields (listed in TIMING_KEYS), which are removed before comparing.
The chains are also compared across thread counts: chain k draws from its own seed, so 1 and 2
threads give the same samples.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TIMING_KEYS = {"seconds", "seconds_likelihood", "seconds_prior", "ground_seconds",
               "parse_seconds", "build_seconds", "time", "timings_s"}
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(cmd, cwd):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, timeout=600)
    if p.returncode != 0:
        failures.append(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.decode()[:300]}")
    return p.stdout


def strip_timing(value):
    if isinstance(value, dict):
        return {k: strip_timing(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [strip_timing(v) for v in value]
    return value


def no_timing_text(text, what):
    # A duration ("0.12 s", "12 ms") or a "time:" line would differ from run to run.
    bad = [l for l in text.decode().splitlines()
           if re.search(r"\btime:|\d\s*(s|ms|sec|seconds)\b", l)]
    check(not bad, f"{what}: no timing in the default output {bad[:2]}")


def main():
    ksmc = os.path.abspath(sys.argv[1])
    smokers = os.path.join(ROOT, "tests", "data", "corpus", "probcog", "test_smokers")
    model = os.path.join(smokers, "wts.smoking.mln")
    db = os.path.join(smokers, "smoking-test-peopleonly.db")
    with tempfile.TemporaryDirectory() as d:
        for method in ("mcsat", "gibbs"):
            outputs = {}
            for threads in ("1", "2"):
                base = [ksmc, "infer", model, "-e", db, "-q", "Smokes,Cancer", "--method", method,
                        "--exact-below", "0", "--seed", "7", "--chains", "2", "--threads",
                        threads, "--samples", "3000"]
                a, b = run(base, d), run(base, d)
                what = f"infer --method {method} --chains 2 --threads {threads}"
                check(a == b and len(a) > 0, f"{what}: two runs byte-identical")
                no_timing_text(a, what)
                ja = run(base + ["--format", "json"], d)
                jb = run(base + ["--format", "json"], d)
                check(strip_timing(json.loads(ja)) == strip_timing(json.loads(jb)),
                      f"{what} --format json: identical but for {sorted(TIMING_KEYS)}")
                outputs[threads] = a
            check(outputs["1"] == outputs["2"], f"infer --method {method}: 1 thread = 2 threads")

        scene = os.path.join(ROOT, "examples", "scenes", "fig1.scene.json")
        rules = os.path.join(ROOT, "rules", "tabletop.mln")
        runs = []
        for i in range(2):
            cmd = [ksmc, "scene", "analyze", scene, "-r", rules, "--seed", "5", "--iterations",
                   "60", "--report", f"r{i}.json", "--graph", f"g{i}.dot"]
            runs.append(run(cmd, d))
        check(runs[0] == runs[1] and len(runs[0]) > 0, "scene analyze: stdout byte-identical")
        no_timing_text(runs[0], "scene analyze")
        g = [open(os.path.join(d, f"g{i}.dot"), "rb").read() for i in range(2)]
        check(g[0] == g[1], "scene analyze --graph .dot: byte-identical")
        r = [json.load(open(os.path.join(d, f"r{i}.json"))) for i in range(2)]
        check(strip_timing(r[0]) == strip_timing(r[1]),
              f"scene analyze --report: identical but for {sorted(TIMING_KEYS)}")
    print(f"{len(failures)} failures")
    for f in failures:
        print("  " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
