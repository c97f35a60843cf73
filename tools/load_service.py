#!/usr/bin/env python3
"""Long load run of `tandem serve` (the suite's load test is the bounded version: 300 requests).

Starts `build/tandem serve` on a free loopback port with a scratch scene root (the bundled scenes,
their meshes as a data root), then sends N requests (default 1200) from C concurrent clients
(default 16), about 30% of them malformed in many ways, and reports: requests, answers per status
class and per error code, connection failures (resets, timeouts), latency percentiles per kind,
the plans that did not end `done`, and the peak resident set of the service process (VmHWM) and of
its largest worker process (from /healthz). Exits non-zero on any 5xx, connection failure, a
malformed request answered other than with a 4xx naming the problem, or a dead service.
Loopback only; bounded in count and time.

  /usr/bin/python3 tools/load_service.py [--requests 1200] [--clients 16] [--workers 2] [--max-plan-time 60]
                                        [--binary build/tandem]
"""
import argparse
import collections
import http.client
import json
import os
import random
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Client:
    def __init__(self, port):
        self.port = port

    def send(self, method, path, body=None, content_type="application/json", headers=None):
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=120)
        try:
            h = dict(headers or {})
            if body is not None:
                h["Content-Type"] = content_type
            conn.request(method, path, body=body, headers=h)
            r = conn.getresponse()
            return r.status, r.read()
        finally:
            conn.close()


def error_of(body):
    try:
        e = json.loads(body)["error"]
        return e["code"], e["message"]
    except Exception:
        return "", ""


def malformed_kinds(case1):
    mesh = case1.replace("    box: {size_m: [1.69, 0.08, 0.08]}", "    mesh: {file: ../meshes/pmb2/base_collision.stl, scale: 1e300}")
    j = lambda o: json.dumps(o).encode()
    return [
        # (method, path, body, content type, status, code, text the message must name)
        ("POST", "/v1/plans", b'{"scene": "paper-case1"', None, 400, "invalid_json", "not valid JSON"),
        ("POST", "/v1/plans", b'{"scene": "paper-case1", "x": -1e400}', None, 400, "invalid_json", "out of the range"),
        ("POST", "/v1/plans", b'{"scene": "paper\xff"}', None, 400, "invalid_json", "UTF-8"),
        ("POST", "/v1/plans", b'{"scene": "\\ud800"}', None, 400, "invalid_json", "surrogate"),
        ("POST", "/v1/plans", b'{"scene": 7}', None, 400, "invalid_request", "scene: expected a string"),
        ("POST", "/v1/plans", b'{"scene": "paper-case1", "method": "fastest"}', None, 400, "invalid_override", "fastest"),
        ("POST", "/v1/plans", b'{"scene": "paper-case1", "task": {"goal": [1, 2]}}', None, 400, "invalid_override", "task.goal"),
        ("POST", "/v1/plans", b'{"scene": "paper-case1", "priority": 1}', None, 400, "invalid_request", "priority"),
        ("POST", "/v1/plans", b'{"scene": "../../etc/passwd"}', None, 403, "path_outside_scene_root", "etc/passwd"),
        ("POST", "/v1/plans", b'{"scene": "escape"}', None, 403, "path_outside_scene_root", "escape"),
        ("POST", "/v1/plans", j({"scene_yaml": case1.replace("box: {size_m: [1.69, 0.08, 0.08]}", "mesh: {file: /etc/hostname}")}),
         None, 403, "path_outside_scene_root", "object.geometry.mesh.file"),
        ("POST", "/v1/plans", j({"scene_yaml": mesh}), None, 400, "invalid_scene", "mesh.scale"),
        ("POST", "/v1/plans", j({"scene_yaml": "format: tandem-scene/1\nrobots: [\n"}), None, 400, "invalid_scene", "scene_yaml"),
        ("POST", "/v1/plans", j({"scene_yaml": "#" * (2 << 20)}), None, 413, "payload_too_large", "larger than the limit"),
        ("POST", "/v1/plans", b'{"scene": "paper-case1"}', "text/plain", 415, "unsupported_media_type", "text/plain"),
        ("POST", "/v1/plans", b"--x\r\nContent-Disposition: form-data; name=\"a\"\r\n\r\n1\r\n--x--\r\n",
         "multipart/form-data; boundary=x", 415, "unsupported_media_type", "multipart/form-data"),
        ("PUT", "/v1/plans", b'{"scene": "paper-case1"}', None, 405, "method_not_allowed", "PUT"),
        ("DELETE", "/healthz", None, None, 405, "method_not_allowed", "DELETE"),
        ("GET", "/v1/plans/0123456789abcdef", None, None, 404, "plan_not_found", "0123456789abcdef"),
        ("GET", "/v1/plans/%2e%2e%2fetc/summary", None, None, 404, "not_found", "etc"),
        ("GET", "/v1/nothing", None, None, 404, "not_found", "/v1/nothing"),
    ]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--requests", type=int, default=1200)
    ap.add_argument("--clients", type=int, default=16)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--binary", default=os.path.join(ROOT, "build/tandem"))
    ap.add_argument("--max-plan-time", type=float, default=60.0, help="tandem serve --max-plan-time")
    args = ap.parse_args()

    scratch = tempfile.mkdtemp(prefix="tandem-load-")
    scenes, meshes = os.path.join(scratch, "scenes"), os.path.join(scratch, "meshes")
    shutil.copytree(os.path.join(ROOT, "scenes"), scenes)
    shutil.copytree(os.path.join(ROOT, "meshes"), meshes)
    os.symlink("/etc/hostname", os.path.join(scenes, "escape.yaml"))
    case1 = open(os.path.join(scenes, "paper-case1.yaml")).read()
    port = free_port()
    server = subprocess.Popen([args.binary, "serve", "--port", str(port), "--scene-root", scenes, "--data-root", meshes,
                               "--workers", str(args.workers), "--max-queue", "256", "--max-results", "2048",
                               "--max-plan-time", str(args.max_plan_time)],
                              stderr=subprocess.DEVNULL)
    client = Client(port)
    try:
        for _ in range(200):
            try:
                client.send("GET", "/healthz")
                break
            except OSError:
                time.sleep(0.05)
        good_plans = [b'{"scene": "paper-case1"}', b'{"scene": "paper-case1", "method": "centralized"}',
                      json.dumps({"scene_yaml": case1.replace("enabled: false", "enabled: true")}).encode(),
                      b'{"scene": "geb079-corridor"}']
        cheap = [("GET", "/healthz"), ("GET", "/v1/scenes")]
        malformed = malformed_kinds(case1)
        rng = random.Random(20240601)
        kinds = []
        for i in range(args.requests):
            r = rng.random()
            kinds.append(("malformed", rng.randrange(len(malformed))) if r < 0.30 else
                         ("plan", rng.randrange(len(good_plans))) if r < 0.40 else ("cheap", rng.randrange(len(cheap))))

        lock = threading.Lock()
        stats = collections.Counter()
        codes = collections.Counter()
        latency = collections.defaultdict(list)
        problems = []
        plan_ids = []
        next_index = [0]

        def record(kind, status, seconds):
            with lock:
                stats["%dxx" % (status // 100)] += 1
                latency[kind].append(seconds)

        def one(kind, index):
            t = time.time()
            try:
                if kind == "malformed":
                    method, path, body, ctype, status, code, named = malformed[index]
                    got, answer = client.send(method, path, body, ctype or "application/json")
                    c, message = error_of(answer)
                    with lock:
                        codes[c] += 1
                    if got != status or c != code or named not in message:
                        with lock:
                            problems.append("%s %s: got %d %s (%s), wanted %d %s" % (method, path, got, c, message[:120], status, code))
                elif kind == "plan":
                    got, answer = client.send("POST", "/v1/plans", good_plans[index])
                    if got == 202:
                        with lock:
                            plan_ids.append(json.loads(answer)["id"])
                    else:
                        with lock:
                            problems.append("plan refused: %d %s" % (got, answer[:200]))
                else:
                    got, _ = client.send(*cheap[index])
                record(kind, got, time.time() - t)
            except OSError as e:
                with lock:
                    stats["connection_failures"] += 1
                    problems.append("%s: %s" % (kind, e))

        def worker():
            while True:
                with lock:
                    if next_index[0] >= len(kinds):
                        return
                    kind, index = kinds[next_index[0]]
                    next_index[0] += 1
                one(kind, index)

        started = time.time()
        threads = [threading.Thread(target=worker) for _ in range(args.clients)]
        [t.start() for t in threads]
        [t.join() for t in threads]
        sent_s = time.time() - started
        # Every plan to its end (polling counts as requests too).
        states = collections.Counter()
        polls = 0
        deadline = time.time() + 1800
        for pid in plan_ids:
            while time.time() < deadline:
                t = time.time()
                got, answer = client.send("GET", "/v1/plans/" + pid)
                polls += 1
                record("poll", got, time.time() - t)
                status_json = json.loads(answer) if got == 200 else {}
                state = status_json.get("state", "http_%d" % got)
                if state not in ("queued", "running"):
                    states[state] += 1
                    if state != "done":
                        problems.append("plan %s ended %s: %s" % (pid, state, status_json.get("error")))
                    break
                time.sleep(0.05)
        total_s = time.time() - started
        status, health = client.send("GET", "/healthz")
        health = json.loads(health)
        hwm_kb = 0
        with open("/proc/%d/status" % server.pid) as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    hwm_kb = int(line.split()[1])
        alive = server.poll() is None and status == 200

        def pct(values, p):
            values = sorted(values)
            return values[min(len(values) - 1, int(p / 100.0 * len(values)))] if values else float("nan")

        print("requests: %d sent by %d clients in %.1f s, plus %d status polls (all plans ended after %.1f s)"
              % (args.requests, args.clients, sent_s, polls, total_s))
        print("answers: " + ", ".join("%s %d" % (k, v) for k, v in sorted(stats.items())))
        print("malformed answered by code: " + ", ".join("%s %d" % (k, v) for k, v in sorted(codes.items())))
        print("plans: %d submitted, final states: %s" % (len(plan_ids), dict(states)))
        for kind in ("cheap", "malformed", "plan", "poll"):
            v = latency[kind]
            if v:
                print("latency %-9s n=%-5d p50 %.4f s  p90 %.4f s  p99 %.4f s  max %.4f s"
                      % (kind, len(v), pct(v, 50), pct(v, 90), pct(v, 99), max(v)))
        print("peak RSS: service process %.1f MB (VmHWM), largest worker process %.1f MB; workers crashed: %d"
              % (hwm_kb / 1024.0, health.get("worker_peak_rss_kb", 0) / 1024.0, health.get("workers_crashed", -1)))
        print("service alive: %s" % alive)
        for p in problems[:20]:
            print("PROBLEM: " + p)
        failed = (stats["5xx"] or stats["connection_failures"] or problems or not alive
                  or states.get("done", 0) != len(plan_ids))
        sys.exit(1 if failed else 0)
    finally:
        server.terminate()
        server.wait(timeout=30)
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
