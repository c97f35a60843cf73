#!/usr/bin/python3
"""What does the final time T of the paper's example depend on?  A parameter sweep.

Usage:
    /usr/bin/python3 tools/paper_sweep.py [--scene scenes/paper-case1.yaml] [--tandem build/tandem]
                                          [--methods leader-follower,centralized] [--markdown]
                                          [--keep DIR]

For every variant (one generator parameter changed against the scene; scene copies are written
to a temporary folder under /tmp, never into the repository) and every method it runs
`tandem plan` twice:
  1. the variant as it is (e_p = e_v as in the scene, 0.01): T = the planner's own stop time;
  2. the variant with e_p = e_v = 1e-6 and time_limit_s = 40 (--tight-time-limit), so that the trajectory runs on past
     the moment any criterion with tolerance 0.01 holds (a run that stops at that time
     limit is used as well: the criteria are evaluated up to its end); from its trajectory.csv we compute when
     each of these would first hold permanently (from then on to the end of the run), with
     e_p = e_v = 0.01 (or the variant's e_v):
       eq78      |f1 - pf| < e_p and |qdot_1| < e_v and |qdot_2| < e_v, norms over all 8
                 components of qdot_i (x, y, theta, both wheel angles, 3 joints), as printed;
       eq78-nowh the same without the two wheel-angle rates (6 components per robot);
       pos       |f1 - pf| < e_p only.
     f1 is the object pose (obj.x, obj.y, obj.phi; the closed chain holds to ~1e-9 m), the
     orientation error is not wrapped (as in the planner). The crossing time is interpolated
     linearly between the two samples around the last violation (output at 100 Hz; --samples
     gives the first sample instead).
Columns: cond_E_max and jl_use (joint_limit_use_max) come from the planner's summary.json.
The eq78 column recomputed from the CSV checks the method against the planner's own T.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

VARIANTS = (
    [("baseline", {})]
    + [("sigma=%g" % v, {"sigma": repr(v)}) for v in (0.001, 0.1, 1.0)]
    + [("rho_m=%g" % v, {"rho_m": repr(v)}) for v in (1e-4, 1e-3, 0.1)]
    + [("manipulability=arm", {"manipulability": "arm"})]
    + [("free_joints=%s" % v, {"free_joints": v}) for v in ("[0, 1]", "[0, 2]")]
    + [("e_v=%g" % v, {"e_v": repr(v)}) for v in (0.02, 0.05)]
)


def set_key(text, key, value):
    """Replace the value of the one line `key: ...` (keeping indentation and comment)."""
    pat = re.compile(r"^(\s*)%s:[ \t]*[^#\n]*?(\s*(#.*)?)$" % re.escape(key), re.M)
    hits = pat.findall(text)
    if len(hits) != 1:
        sys.exit("key %r found %d times in the scene" % (key, len(hits)))
    return pat.sub(lambda m: "%s%s: %s%s" % (m.group(1), key, value, m.group(2)), text)


def read_csv(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        data = np.array([[float(v) for v in row] for row in r if row])
    return {h: data[:, k] for k, h in enumerate(header)}


def run(tandem, scene_path, method, out_dir):
    cmd = [tandem, "plan", scene_path, "--method", method, "--out", out_dir, "-q"] + EXTRA_ARGS
    p = subprocess.run(cmd, capture_output=True, text=True)
    path = os.path.join(out_dir, "summary.json")
    if not os.path.exists(path):  # no summary at all: report the process error
        err = p.stderr.strip().splitlines()
        return None, err[-1] if err else "rc %d" % p.returncode
    with open(path) as f:  # failed runs (rc != 0) still write a summary with status and message
        return json.load(f), None


INTERPOLATE = True
EXTRA_ARGS = []


def first_permanent(t, margin):
    """First time from which margin(t) < 0 holds to the end; linear interpolation between the
    samples around the last violation (or the first good sample with --samples)."""
    bad = np.nonzero(margin >= 0)[0]
    if len(bad) == 0:
        return t[0]
    k = bad[-1]
    if k == len(t) - 1:
        return math.nan  # still violated at the end of the run
    if not INTERPOLATE:
        return t[k + 1]
    m0, m1 = margin[k], margin[k + 1]
    return t[k] + (t[k + 1] - t[k]) * m0 / (m0 - m1)


def criteria_times(traj, goal, e_p, e_v):
    t = traj["t"]
    perr = np.sqrt((traj["obj.x"] - goal[0]) ** 2 + (traj["obj.y"] - goal[1]) ** 2
                   + (traj["obj.phi"] - goal[2]) ** 2)
    all_c = ["x_dot", "y_dot", "theta_dot", "phi1_dot", "phi2_dot", "q1_dot", "q2_dot", "q3_dot"]
    nowh = [c for c in all_c if not c.startswith("phi")]

    def vnorm(i, comps):
        return np.sqrt(sum(traj["r%d.%s" % (i, c)] ** 2 for c in comps))

    pos = perr / e_p - 1
    v_all = np.maximum(vnorm(1, all_c), vnorm(2, all_c)) / e_v - 1
    v_nowh = np.maximum(vnorm(1, nowh), vnorm(2, nowh)) / e_v - 1
    return {
        "eq78": first_permanent(t, np.maximum(pos, v_all)),
        "eq78-nowh": first_permanent(t, np.maximum(pos, v_nowh)),
        "pos": first_permanent(t, pos),
        "vel-all": first_permanent(t, v_all),
        "vel-nowh": first_permanent(t, v_nowh),
        "t_end": t[-1],
    }


def fmt(x, w=7):
    return ("%*.2f" % (w, x)) if x == x else "%*s" % (w, "n/a")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="scenes/paper-case1.yaml")
    ap.add_argument("--tandem", default="build/tandem")
    ap.add_argument("--methods", default="leader-follower,centralized")
    ap.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    ap.add_argument("--keep", help="keep scene copies and outputs in this folder (under /tmp)")
    ap.add_argument("--samples", action="store_true",
                    help="report the first output sample instead of interpolating the crossing")
    ap.add_argument("--only", help="comma-separated variant names (default: all), e.g. baseline")
    ap.add_argument("--tandem-args", default="",
                    help="extra arguments for every `tandem plan`, e.g. '--reading time-scaling'")
    ap.add_argument("--tight-time-limit", default="40",
                    help="time_limit_s of the e_p = e_v = 1e-6 rerun (default 40)")
    args = ap.parse_args()
    global INTERPOLATE, EXTRA_ARGS
    INTERPOLATE = not args.samples
    EXTRA_ARGS = args.tandem_args.split()
    only = set(args.only.split(",")) if args.only else None

    with open(args.scene) as f:
        base = f.read()
    work = args.keep or tempfile.mkdtemp(prefix="paper_sweep_")
    os.makedirs(work, exist_ok=True)
    e_p_scene = float(re.search(r"^\s*e_p:\s*([^\s#]+)", base, re.M).group(1))
    e_v_scene = float(re.search(r"^\s*e_v:\s*([^\s#]+)", base, re.M).group(1))

    rows = []
    for name, changes in VARIANTS:
        if only is not None and name not in only:
            continue
        for method in args.methods.split(","):
            text = base
            for k, v in changes.items():
                text = set_key(text, k, v)
            tag = re.sub(r"[^A-Za-z0-9_.=-]", "", name.replace(" ", "")) + "-" + method
            sc = os.path.join(work, tag + ".yaml")
            with open(sc, "w") as f:
                f.write(text)
            summ, err = run(args.tandem, sc, method, os.path.join(work, tag))
            e_v = float(changes.get("e_v", e_v_scene))
            tight = set_key(set_key(set_key(text, "e_p", "1e-6"), "e_v", "1e-6"), "time_limit_s", args.tight_time_limit)
            sct = os.path.join(work, tag + "-tight.yaml")
            with open(sct, "w") as f:
                f.write(tight)
            summ_t, err_t = run(args.tandem, sct, method, os.path.join(work, tag + "-tight"))
            row = {"variant": name, "method": method, "T": math.nan, "status": err or ""}
            if summ is not None:
                row["T"] = summ["final_time_s"] if summ.get("converged") else math.nan
                row["status"] = summ.get("status", "")
                if not summ.get("converged"):
                    m = re.search(r"near t = ([0-9.]+)", summ.get("message", ""))
                    row["status"] += (" @%.2fs" % float(m.group(1))) if m else ""
                row["cond_E_max"] = summ.get("cond_E_max", math.nan)
                row["jl_use"] = summ.get("joint_limit_use_max", math.nan)
            if summ_t is not None and summ_t.get("status") in ("converged", "not_converged"):
                traj = read_csv(os.path.join(work, tag + "-tight", "trajectory.csv"))
                goal = summ_t["parameters"]["task"]["goal"]
                row.update(criteria_times(traj, goal, e_p_scene, e_v))
                row["tight_status"] = summ_t.get("status", "")
            else:
                row["tight_status"] = err_t or summ_t.get("status", "")
            rows.append(row)
            print("done: %-22s %-16s T=%s" % (name, method, fmt(row["T"])), file=sys.stderr)

    cols = [("variant", 20), ("method", 15), ("T", 7), ("eq78", 7), ("eq78-nowh", 9), ("pos", 7),
            ("vel-all", 7), ("vel-nowh", 8), ("cond_E_max", 10), ("jl_use", 6), ("status", 26)]
    if args.markdown:
        print("| " + " | ".join(c for c, _ in cols) + " |")
        print("|" + "|".join("---" for _ in cols) + "|")
    else:
        print(" ".join("%*s" % (w, c) for c, w in cols))
    for r in rows:
        cells = []
        for c, w in cols:
            v = r.get(c, "")
            if c in ("variant", "method", "status"):
                cells.append("%-*s" % (w, v) if not args.markdown else str(v))
            elif c == "cond_E_max":
                cells.append("%*.3g" % (w, v) if v != "" else "")
            elif c == "jl_use":
                cells.append("%*.3f" % (w, v) if v != "" else "")
            else:
                cells.append(fmt(v, w) if v != "" else "")
        if args.markdown:
            print("| " + " | ".join(s.strip() for s in cells) + " |")
        else:
            print(" ".join(cells))
    print("\nT: planner's stop time (eq. 78, e_p = e_v = %g unless the variant sets e_v); the other "
          "time columns come from a rerun with e_p = e_v = 1e-6 (time_limit_s 40): first time from "
          "which the criterion holds to the end of that run. vel-*: the velocity half alone."
          % e_p_scene, file=sys.stderr if not args.markdown else sys.stdout)
    if not args.keep:
        print("scene copies and outputs: %s" % work, file=sys.stderr)


if __name__ == "__main__":
    main()
