#!/usr/bin/env python3
"""Runs one JSON-RPC golden exchange against `ksmc lsp`.

A case folder holds the files the exchange opens, `requests.jsonl` (one message a line; `${DIR}`
is the folder the case is copied to, `${URI}` is `file://${DIR}`) and `expected.jsonl` (every
message the server sent, in order, with the folder replaced by `${DIR}` again). A line
`{"$delete": "FILE"}` deletes a file of the copy once the server answered every request sent so
far; a line starting with `#` is a comment. The server's exit code must be 0 (after shutdown and
exit) unless the case has a file `expected.code`.

    run_exchange.py CASE_DIR KSMC [--update]
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading


def frame(obj):
    body = json.dumps(obj, ensure_ascii=False).encode()
    return b"Content-Length: %d\r\n\r\n" % len(body) + body


def read_messages(stream, out, cond):
    while True:
        length = None
        while True:
            line = stream.readline()
            if not line:
                with cond:
                    out.append(None)
                    cond.notify_all()
                return
            line = line.strip()
            if not line:
                break
            key, _, value = line.partition(b":")
            if key.lower() == b"content-length":
                length = int(value.strip())
        body = stream.read(length)
        with cond:
            out.append(json.loads(body))
            cond.notify_all()


def main():
    case, ksmc = sys.argv[1], sys.argv[2]
    update = "--update" in sys.argv[3:]
    tmp = tempfile.mkdtemp(prefix="ksmc-lsp-")
    work = os.path.join(tmp, "case")
    shutil.copytree(case, work)
    uri_dir = "file://" + work
    with open(os.path.join(case, "requests.jsonl"), encoding="utf-8") as f:
        lines = [l for l in f.read().splitlines() if l.strip() and not l.startswith("#")]
    proc = subprocess.Popen([ksmc, "lsp"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, cwd=work)
    received, cond = [], threading.Condition()
    reader = threading.Thread(target=read_messages, args=(proc.stdout, received, cond))
    reader.start()
    pending = set()
    try:
        for line in lines:
            line = line.replace("${URI}", uri_dir).replace("${DIR}", work)
            if line.startswith("RAW "):  # bytes sent as they are (framing tests)
                proc.stdin.write(json.loads(line[4:]).encode())
                proc.stdin.flush()
                continue
            msg = json.loads(line)
            if "$delete" in msg:
                with cond:
                    ok = cond.wait_for(lambda: all(any(isinstance(m, dict) and m.get("id") == i
                                                       and "method" not in m for m in received)
                                                   for i in pending) or None in received, 20)
                if not ok:
                    raise SystemExit("timed out waiting for responses before $delete")
                os.remove(os.path.join(work, msg["$delete"]))
                continue
            if "id" in msg and "method" in msg:
                pending.add(msg["id"])
            proc.stdin.write(frame(msg))
            proc.stdin.flush()
        proc.stdin.close()
        code = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
        reader.join(5)
    stderr = proc.stderr.read().decode(errors="replace")
    got = [m for m in received if m is not None]
    text = "\n".join(json.dumps(m, ensure_ascii=False, sort_keys=True) for m in got) + "\n"
    text = text.replace(uri_dir, "${URI}").replace(work, "${DIR}")
    shutil.rmtree(tmp, ignore_errors=True)
    expected_code = 0
    code_file = os.path.join(case, "expected.code")
    if os.path.exists(code_file):
        expected_code = int(open(code_file).read().strip())
    exp_path = os.path.join(case, "expected.jsonl")
    if update:
        with open(exp_path, "w", encoding="utf-8") as f:
            f.write(text)
        print("updated", exp_path)
        return 0
    expected = open(exp_path, encoding="utf-8").read() if os.path.exists(exp_path) else ""
    ok = True
    exp_msgs = [json.loads(l) for l in expected.splitlines() if l.strip()]
    got_msgs = [json.loads(l) for l in text.splitlines() if l.strip()]
    if exp_msgs != got_msgs:
        ok = False
        print("messages differ.\n--- expected\n" + expected + "--- got\n" + text)
    if code != expected_code:
        ok = False
        print(f"exit code {code}, expected {expected_code}; stderr:\n{stderr}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
