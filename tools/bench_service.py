#!/usr/bin/env python3
"""Service throughput: plans per second of `tandem serve` at 1, 2 and 8 concurrent clients.

Starts `build/tandem serve` on a free loopback port with --workers W (default 2), posts case-1
plans (`paper-case1`) and polls them to completion; bounded: N plans per row, loopback only.

  /usr/bin/python3 tools/bench_service.py [--plans 16] [--workers 2] [--binary build/tandem]
"""
import argparse
import json
import socket
import subprocess
import threading
import time
import urllib.request


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plans", type=int, default=16)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--binary", default="build/tandem")
    args = ap.parse_args()
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    server = subprocess.Popen([args.binary, "serve", "--port", str(port), "--scene-root", "scenes",
                               "--workers", str(args.workers)], stderr=subprocess.DEVNULL)
    try:
        for _ in range(100):
            try:
                urllib.request.urlopen(base + "/healthz", timeout=1)
                break
            except OSError:
                time.sleep(0.05)

        def call(method, path, body=None):
            req = urllib.request.Request(base + path, data=body, method=method,
                                         headers={"Content-Type": "application/json"})
            with urllib.request.urlopen(req, timeout=60) as r:
                return json.load(r)

        def one_plan():
            pid = call("POST", "/v1/plans", b'{"scene": "paper-case1"}')["id"]
            while True:
                state = call("GET", "/v1/plans/" + pid)["state"]
                if state not in ("queued", "running"):
                    assert state == "done", state
                    return
                time.sleep(0.005)

        print(f"workers {args.workers}, {args.plans} case-1 plans per row")
        for clients in (1, 2, 8):
            lock, left, latencies = threading.Lock(), [args.plans], []

            def worker():
                while True:
                    with lock:
                        if left[0] == 0:
                            return
                        left[0] -= 1
                    t = time.time()
                    one_plan()
                    latencies.append(time.time() - t)

            t0 = time.time()
            threads = [threading.Thread(target=worker) for _ in range(clients)]
            [t.start() for t in threads]
            [t.join() for t in threads]
            dt = time.time() - t0
            latencies.sort()
            print(f"{clients} clients: {args.plans / dt:.2f} plans/s, median latency {latencies[len(latencies) // 2]:.3f} s")
    finally:
        server.terminate()
        server.wait(timeout=10)


if __name__ == "__main__":
    main()
