#!/usr/bin/env python3
"""Accuracy of `tandem plan` output against a tight reference run (docs/PERFORMANCE.md, "The core
toward 1000x").

For each scene and method: plans the scene as it is with every binary given, and once more with
the reference binary on a copy whose integrator tolerances are tightened (rel_tol 1e-12, abs_tol
1e-14 by default); prints, per binary, the largest absolute error over the common 100 Hz samples
of q, qd, qdd and u (the trajectory.csv columns), the final time, its difference to the first
binary's, and the right-hand-side count.

  tools/bench/integrator_accuracy.py --reference <main>/build/tandem \
      --binary main=<main>/build/tandem --binary new=build/tandem \
      --binary new-0.2=build/tandem,max_step_s=0.2 \
      scenes/paper-case1.yaml scenes/paper-case2.yaml scenes/long-beam.yaml
"""

import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile


def plan(binary, scene, method, out):
    subprocess.run([binary, "plan", scene, "--method", method, "--out", out], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "trajectory.csv")) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    return summary, header, data


def groups(header):
    """Column indices of q, qd, qdd and u."""
    out = {"q": [], "qd": [], "qdd": [], "u": []}
    for i, name in enumerate(header):
        m = re.match(r"r\d+\.(.+)$", name)
        if not m:
            continue
        field = m.group(1)
        if field.endswith("_ddot"):
            out["qdd"].append(i)
        elif field.endswith("_dot"):
            out["qd"].append(i)
        elif re.match(r"u\d+$", field):
            out["u"].append(i)
        elif field != "w":
            out["q"].append(i)
    return out


def errors(header, data, reference):
    cols = groups(header)
    by_time = {round(r[0], 9): r for r in reference}
    worst = {k: 0.0 for k in cols}
    for row in data:
        ref = by_time.get(round(row[0], 9))
        if ref is None:
            continue
        for k, idx in cols.items():
            worst[k] = max(worst[k], max(abs(row[i] - ref[i]) for i in idx))
    return worst


def scene_copy(scene, settings, directory, prefix):
    """A copy of `scene` in `directory` with each key of `settings` (a key that occurs once in the
    file, e.g. rel_tol or max_step_s) set to its value; the scene itself when there are none."""
    if not settings:
        return scene
    with open(scene) as f:
        text = f.read()
    for key, value in settings.items():
        text, n = re.subn(r"(\n\s*" + re.escape(key) + r":\s*)[^\s#]+", r"\g<1>" + value, text)
        if n != 1:
            sys.exit(f"{scene}: expected one '{key}:' key, found {n}")
    path = os.path.join(directory, prefix + "-" + os.path.basename(scene))
    with open(path, "w") as f:
        f.write(text)
    return path


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--reference", required=True, help="binary for the tight run")
    p.add_argument("--binary", action="append", required=True,
                   help="name=path[,key=value...]: one per run compared; key=value pairs change the scene's copy "
                        "(e.g. max_step_s=0.2)")
    p.add_argument("--methods", default="leader-follower,centralized")
    p.add_argument("--rel-tol", default="1e-12")
    p.add_argument("--abs-tol", default="1e-14")
    p.add_argument("scenes", nargs="+")
    args = p.parse_args()
    binaries = []
    for b in args.binary:
        name, rest = b.split("=", 1)
        path, *pairs = rest.split(",")
        binaries.append((name, path, dict(pair.split("=", 1) for pair in pairs)))
    with tempfile.TemporaryDirectory() as tmp:
        print("| scene | method | binary | max error q / qd / qdd / u | final time (s) | - first binary's | rhs |")
        print("|---|---|---|---|---|---|---|")
        for scene in args.scenes:
            tight = scene_copy(scene, {"rel_tol": args.rel_tol, "abs_tol": args.abs_tol}, tmp, "tight")
            for method in args.methods.split(","):
                _, _, reference = plan(args.reference, tight, method, os.path.join(tmp, "ref"))
                first = None
                for name, binary, settings in binaries:
                    copy = scene_copy(scene, settings, tmp, name)
                    summary, header, data = plan(binary, copy, method, os.path.join(tmp, name))
                    e = errors(header, data, reference)
                    t = summary["final_time_s"]
                    first = t if first is None else first
                    print(f"| {os.path.basename(scene)} | {method} | {name} | "
                          f"{e['q']:.2g} / {e['qd']:.2g} / {e['qdd']:.2g} / {e['u']:.2g} | {t:.9f} | "
                          f"{t - first:+.1e} | {summary['rhs_evaluations']} |")


if __name__ == "__main__":
    main()
