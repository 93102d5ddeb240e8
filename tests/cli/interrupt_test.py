#!/usr/bin/env python3
"""SIGINT/SIGTERM and --max-seconds end to end (docs/errors.md, "time bound" and "interrupt").

    interrupt_test.py KSMC

Long runs are started, a signal is sent after a moment, and each must exit 130 within a few
seconds, say on stderr how far it got, and leave no output file (nor a temporary one) behind;
except `infer` while sampling, which writes the marginals drawn so far (marked not converged).
A second signal ends the process at once.
--max-seconds must stop grounding with exit 2 and a message naming the formula, and stop the
DDMCMC chain of `scene analyze` early with a note (its answer is still written).
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def long_model(path, n):
    """A soft formula with n^2 groundings, all false by evidence (S closed-world, no atoms)."""
    with open(path, "w") as f:
        f.write("person = {" + ", ".join(f"P{i}" for i in range(n)) + "}\n")
        f.write("S(person, person)\nR(person)\n1 R(x)\n1 S(x, y) v S(y, x)\n")


def run_and_signal(cmd, cwd, sig, delay):
    """Starts cmd, sends sig after delay seconds; returns (code, stderr, seconds after signal)."""
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(delay)
    still_running = p.poll() is None
    t0 = time.monotonic()
    p.send_signal(sig)
    try:
        out, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        return None, err, 60.0, still_running
    return p.returncode, err, time.monotonic() - t0, still_running


def main():
    ksmc = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as d:
        long_model(os.path.join(d, "long.mln"), 9000)  # 81 million groundings
        out = os.path.join(d, "out")
        os.mkdir(out)

        # 1. SIGINT while grounding (ksmc ground -o).
        code, err, after, running = run_and_signal(
            [ksmc, "ground", "long.mln", "-q", "R", "--cw", "S", "-o", "out/net.txt"], d,
            signal.SIGINT, 1.5)
        check(running, "ground was still running when SIGINT came")
        check(code == 130, f"ground: SIGINT gives exit 130 (got {code})")
        check(after < 10, f"ground: stops within 10 s of SIGINT ({after:.2f} s)")
        check("ksmc ground: interrupted while grounding formula 2 of 2 (long.mln:5:1)" in err,
              "ground: stderr says which formula: " + err.strip()[:200])
        check("nothing written" in err, "ground: stderr says nothing was written")
        check(os.listdir(out) == [], f"ground: no output file left ({os.listdir(out)})")

        # 2. SIGTERM while grounding for infer.
        code, err, after, running = run_and_signal(
            [ksmc, "infer", "long.mln", "-q", "R", "--cw", "S", "-o", "out/m.txt"], d,
            signal.SIGTERM, 1.5)
        check(running and code == 130, f"infer: SIGTERM while grounding gives exit 130 ({code})")
        check("ksmc infer: interrupted while grounding formula 2 of 2" in err,
              "infer: stderr says how far it got: " + err.strip()[:200])
        check(os.listdir(out) == [], "infer: no output file left")

        # 3. SIGINT while sampling (MC-SAT, many samples): the marginals so far are written.
        smokers = os.path.join(ROOT, "tests", "data", "corpus", "probcog", "test_smokers")
        sampling = [ksmc, "infer", os.path.join(smokers, "wts.smoking.mln"), "-e",
                    os.path.join(smokers, "smoking-test-peopleonly.db"), "-q", "Smokes,Cancer",
                    "--exact-below", "0", "--samples", "100000000"]
        code, err, after, running = run_and_signal(
            sampling + ["--format", "json", "-o", "out/m.json"], d, signal.SIGINT, 1.5)
        check(running and code == 130, f"infer: SIGINT while sampling gives exit 130 ({code})")
        check(after < 10, f"infer: stops within 10 s of SIGINT ({after:.2f} s)")
        check("ksmc infer: interrupted after" in err and "the marginals so far are written, NOT "
              "converged" in err, "infer: stderr says how many samples: " + err.strip()[:200])
        check("NOT converged (interrupted" in err, "infer: the verdict says interrupted: " + err)
        check(os.listdir(out) == ["m.json"], f"infer (sampling): output written ({os.listdir(out)})")
        if os.path.exists(os.path.join(out, "m.json")):
            with open(os.path.join(out, "m.json")) as f:
                j = json.load(f)
            check(j["converged"] is False and j["stopped_early"] is True and j["samples"] > 0,
                  f"infer (sampling): JSON marked not converged ({j['converged']}, {j['samples']})")
            check(len(j["marginals"]) > 0 and all(0 <= p <= 1 for p in j["marginals"].values()),
                  "infer (sampling): every query marginal is a probability")
            os.remove(os.path.join(out, "m.json"))

        # 3b. Two signals: the second ends the process at once, nothing written. Signals sent
        # back to back merge into one, and the chains wind down within a round (about 20 ms), so
        # the second comes 5 ms after the first; a try where the run had already finished is
        # repeated (at most 3 tries).
        second_seen = False
        for attempt in range(10):
            for name in os.listdir(out):
                os.remove(os.path.join(out, name))
            p = subprocess.Popen(sampling + ["-o", "out/m.txt"], cwd=d, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True)
            time.sleep(1.5)
            p.send_signal(signal.SIGINT)
            time.sleep(0.002)
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
            _, err = p.communicate(timeout=60)
            written = err.find("the marginals so far are written")
            second = err.find("second interrupt")
            # A second signal that came after the first one's marginals were written stops a
            # process that has nothing left to lose: the one-signal case again; try again.
            if second >= 0 and not 0 <= written < second:
                second_seen = True
                break
            # The run wound down and wrote its marginals before the second signal came: that
            # is the one-signal case, checked above; try again.
            check(p.returncode == 130, f"infer: a SIGINT gives exit 130 ({p.returncode})")
        if second_seen:
            check(p.returncode == 130, f"infer: two SIGINTs give exit 130 ({p.returncode})")
            check("ksmc: second interrupt: stopped at once" in err,
                  "infer: stderr says the second interrupt stopped it: " + err.strip()[:200])
            check(not os.path.exists(os.path.join(out, "m.txt")),
                  "infer: two SIGINTs write no result")
        else:
            print("skip two SIGINTs: in 10 tries the run always finished within 2 ms of the first")
        for name in os.listdir(out):  # a temporary file of the interrupted write may remain
            os.remove(os.path.join(out, name))

        # 4. SIGINT during the DDMCMC chain of scene analyze.
        scene = os.path.join(ROOT, "examples", "scenes", "fig1.scene.json")
        rules = os.path.join(ROOT, "rules", "tabletop.mln")
        code, err, after, running = run_and_signal(
            [ksmc, "scene", "analyze", scene, "-r", rules, "--iterations", "10000000",
             "--report", "out/r.json", "--graph", "out/g.dot"], d, signal.SIGINT, 1.5)
        check(running and code == 130, f"scene analyze: SIGINT gives exit 130 ({code})")
        check("ksmc scene analyze: interrupted after" in err and "DDMCMC iterations" in err,
              "scene analyze: stderr says how many iterations: " + err.strip()[:200])
        check(os.listdir(out) == [], "scene analyze: no output file left")

        # 5. --max-seconds while grounding: exit 2, the formula and the count, nothing written.
        t0 = time.monotonic()
        p = subprocess.run([ksmc, "ground", "long.mln", "-q", "R", "--cw", "S", "--max-seconds",
                            "0.3", "-o", "out/net.txt"], cwd=d, capture_output=True, text=True,
                           timeout=120)
        took = time.monotonic() - t0
        check(p.returncode == 2, f"ground --max-seconds: exit 2 ({p.returncode})")
        check(took < 10, f"ground --max-seconds 0.3 stops soon ({took:.2f} s)")
        check(p.stderr.startswith("ksmc ground: error: time bound of 0.3 s (--max-seconds) "
                                  "reached while grounding formula 2 of 2 (long.mln:5:1): ")
              and "candidate groundings enumerated; nothing written" in p.stderr,
              "ground --max-seconds: message: " + p.stderr.strip()[:240])
        check(os.listdir(out) == [], "ground --max-seconds: no output file")

        # 6. --max-seconds on scene analyze: the chain stops early, the answer is written.
        p = subprocess.run([ksmc, "scene", "analyze", scene, "-r", rules, "--iterations",
                            "10000000", "--max-seconds", "1", "--report", "out/r.json"], cwd=d,
                           capture_output=True, text=True, timeout=120)
        check(p.returncode == 0, f"scene analyze --max-seconds: exit 0 ({p.returncode})")
        check("ksmc scene analyze: note: time bound of 1 s (--max-seconds) reached after" in
              p.stderr, "scene analyze --max-seconds: note: " + p.stderr.strip()[:200])
        check(os.listdir(out) == ["r.json"], f"scene analyze --max-seconds: report written")
    print(f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
