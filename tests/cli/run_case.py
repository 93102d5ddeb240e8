#!/usr/bin/env python3
"""Runs one end-to-end CLI case: tests/cli/<case>/{cmd, expected.out, expected.err, expected.code}.

`cmd` is one shell command line run in the case folder with `ksmc` on PATH and the variable
ROOT (the repository) set; its input files are in the repository (tests/data, examples, rules).
`expected.code` holds the exit code (default 0).
`expected.out` / `expected.err`, when present, are compared after normalization:
  - an `options` file may say `sort` (sort output lines) and/or `round=N` (round every decimal
    number with more than N digits after the point to N digits);
  - the absolute path of ROOT is replaced by $ROOT.
With --update, the expectation files are rewritten from the actual output.
"""
import os
import re
import subprocess
import sys


def normalize(text, opts, root):
    text = text.replace(root, "$ROOT")
    if "round" in opts:
        digits = int(opts["round"])
        def rnd(m):
            return f"{float(m.group(0)):.{digits}f}"
        text = re.sub(r"-?\d+\.\d{%d,}(?:[eE][-+]?\d+)?" % (digits + 1), rnd, text)
    lines = text.splitlines()
    if "sort" in opts:
        lines.sort()
    return "\n".join(lines) + ("\n" if lines else "")


def main():
    args = sys.argv[1:]
    update = "--update" in args
    args = [a for a in args if a != "--update"]
    case_dir, ksmc = os.path.abspath(args[0]), os.path.abspath(args[1])
    root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    opts = {}
    opt_file = os.path.join(case_dir, "options")
    if os.path.exists(opt_file):
        for word in open(opt_file).read().split():
            key, _, value = word.partition("=")
            opts[key] = value
    cmd = open(os.path.join(case_dir, "cmd")).read().strip()
    env = dict(os.environ, ROOT=root,
               PATH=os.path.dirname(ksmc) + os.pathsep + os.environ.get("PATH", ""))
    proc = subprocess.run(["bash", "-c", cmd], cwd=case_dir, env=env, capture_output=True,
                          text=True, timeout=300)
    out = normalize(proc.stdout, opts, root)
    err = normalize(proc.stderr, opts, root)
    code_file = os.path.join(case_dir, "expected.code")
    if update:
        open(os.path.join(case_dir, "expected.out"), "w").write(out)
        open(os.path.join(case_dir, "expected.err"), "w").write(err)
        open(code_file, "w").write(f"{proc.returncode}\n")
        print(f"updated {case_dir}")
        return 0
    failed = False
    want_code = int(open(code_file).read().strip()) if os.path.exists(code_file) else 0
    if proc.returncode != want_code:
        print(f"exit code {proc.returncode}, expected {want_code}")
        failed = True
    for name, got in (("expected.out", out), ("expected.err", err)):
        path = os.path.join(case_dir, name)
        if os.path.exists(path):
            want = open(path).read()
            if got != want:
                print(f"--- {name} differs\n--- expected:\n{want}--- actual:\n{got}")
                failed = True
    if failed:
        print(f"command: {cmd}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
