#!/usr/bin/python3
"""Draw the equivalents of the figures of Pajak 2018 (Sec. 7) from one `tandem plan` run.

Usage:
    /usr/bin/python3 tools/plot_paper_figures.py OUT_DIR [--scene SCENE.yaml] [--save FIG_DIR]
                                                 [--prefix NAME] [--stats] [--only KINDS]

OUT_DIR holds trajectory.csv and summary.json written by `build/tandem plan SCENE --out OUT_DIR`.
Figures (one PNG each, written to FIG_DIR, default OUT_DIR/figures):
    <prefix>motion.png    top view with 4 snapshots (initial, two intermediate, final) (Figs. 4, 8)
    <prefix>joints.png    q1..q3 of both robots with the joint limits (Figs. 5, 9, 12, 15)
    <prefix>torques.png   u1..u5 of both robots, with the torque limits when the scene has them
                          (Figs. 6, 7, 10, 11, 13, 14, 16, 17)
    <prefix>manip.png     total manipulability w_total over time (Figs. 18, 19)
--stats prints the final time and min/max of every joint angle and every torque (no figures
unless --save is given as well).

Geometry, limits and torque limits are read from summary.json's "parameters" (the scene echo).
--scene is only a fallback for a summary.json without "parameters".
Run with Debian's /usr/bin/python3 (matplotlib); the Agg backend is used, no display needed.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 90


# ----------------------------------------------------------------------------- input
def read_csv(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [[float(v) for v in row] for row in reader if row]
    data = np.array(rows)
    return {name: data[:, k] for k, name in enumerate(header)}


def scene_number(v):
    """Numbers of the scene format: a number, or factors (number or pi) joined by * and /."""
    if isinstance(v, (int, float)):
        return float(v)
    s = str(v).strip()
    sign = 1.0
    if s.startswith("-"):
        sign, s = -1.0, s[1:]
    tokens = re.split(r"([*/])", s)
    val = None
    op = "*"
    for tok in tokens:
        tok = tok.strip()
        if tok in ("*", "/"):
            op = tok
            continue
        x = math.pi if tok == "pi" else float(tok)
        val = x if val is None else (val * x if op == "*" else val / x)
    return sign * val


def params_from_scene(path):
    """Minimal echo of the parameters we need, from the scene YAML (fallback only)."""
    import yaml

    with open(path) as f:
        sc = yaml.safe_load(f)
    robots = []
    for r in sc["robots"]:
        pl = r["platform"]
        size = pl.get("geometry", {}).get("box", {}).get("size_m", [0.5, 0.5, 0.3])
        robots.append({
            "name": r.get("name", "robot"),
            "platform": {"geometry": {"box": {"size_m": [scene_number(s) for s in size]}}},
            "arm": {
                "base_offset_m": scene_number(r["arm"]["base_offset_m"]),
                "links": [{"length_m": scene_number(l["length_m"]),
                           "limits_rad": [scene_number(x) for x in l["limits_rad"]]}
                          for l in r["arm"]["links"]],
            },
            "grasp": {k: scene_number(v) for k, v in r["grasp"].items()},
            "torque_limits_Nm": [scene_number(x) for x in r.get("torque_limits_Nm", [])],
        })
    obj = sc["object"]
    osize = obj.get("geometry", {}).get("box", {}).get("size_m")
    return {
        "name": sc.get("name", ""),
        "robots": robots,
        "object": {"geometry": {"box": {"size_m": [scene_number(s) for s in osize]}} if osize else {}},
        "task": {"goal": [scene_number(x) for x in sc["task"]["goal"]]},
    }


def load(out_dir, scene=None):
    traj = read_csv(os.path.join(out_dir, "trajectory.csv"))
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    params = summary.get("parameters")
    if params is None:
        if scene is None:
            sys.exit("summary.json has no 'parameters'; pass --scene SCENE.yaml")
        params = params_from_scene(scene)
    return traj, summary, params


def robot_geometry(params, i):
    r = params["robots"][i]
    size = r["platform"].get("geometry", {}).get("box", {}).get("size_m", [0.5, 0.5])
    return {
        "name": r.get("name", "robot %d" % (i + 1)),
        "size": (size[0], size[1]),
        "l0": r["arm"]["base_offset_m"],
        "links": [l["length_m"] for l in r["arm"]["links"]],
        "limits": [l["limits_rad"] for l in r["arm"]["links"]],
        "grasp_x": r["grasp"]["x_m"],
        "torque_limits": r.get("torque_limits_Nm", []) or [],
    }


def beam_length(params):
    size = params.get("object", {}).get("geometry", {}).get("box", {}).get("size_m")
    if size:
        return size[0]
    # no box: the two virtual sticks end at the object origin, so the grippers are 2 x_O apart
    return sum(r["grasp"]["x_m"] for r in params["robots"][:2])


def n_robots(traj):
    n = 0
    while ("r%d.x" % (n + 1)) in traj:
        n += 1
    return n


def n_joints(traj, i):
    k = 0
    while ("r%d.q%d" % (i + 1, k + 1)) in traj:
        k += 1
    return k


def n_torques(traj, i):
    k = 0
    while ("r%d.u%d" % (i + 1, k + 1)) in traj:
        k += 1
    return k


def title_of(summary, params):
    g = params.get("generator", {}).get("gains", {})
    bits = [params.get("name", summary.get("scene", "")), summary.get("method", "")]
    if g:
        bits.append("lambda_L=%g" % summary.get("lambda_L", g.get("lambda_L")))
        if g.get("mode") == "auto":
            bits.append("gains auto")
        bits.append(g.get("reading", ""))
    bits.append("T=%.2f s" % summary["final_time_s"])
    return ", ".join(b for b in bits if b)


# ----------------------------------------------------------------------------- figures
def snapshot_indices(traj, beam_len):
    """Initial, final and two intermediate samples at 1/3 and 2/3 of the object's progress
    (arc length of the object origin plus half the beam times the turned angle)."""
    x, y, phi = traj["obj.x"], traj["obj.y"], traj["obj.phi"]
    ds = np.hypot(np.diff(x), np.diff(y)) + 0.5 * beam_len * np.abs(np.diff(phi))
    s = np.concatenate([[0.0], np.cumsum(ds)])
    n = len(s)
    if s[-1] <= 0:
        return [0, n // 3, 2 * n // 3, n - 1]
    return [0, int(np.searchsorted(s, s[-1] / 3)), int(np.searchsorted(s, 2 * s[-1] / 3)), n - 1]


def draw_robot(ax, traj, i, k, geo, color, ls):
    p = "r%d." % (i + 1)
    x, y, th = traj[p + "x"][k], traj[p + "y"][k], traj[p + "theta"][k]
    a, b = geo["size"][0] / 2, geo["size"][1] / 2
    c, s = math.cos(th), math.sin(th)
    corners = [(a, b), (-a, b), (-a, -b), (a, -b), (a, b)]
    ax.plot([x + c * u - s * v for u, v in corners], [y + s * u + c * v for u, v in corners],
            color=color, ls=ls, lw=1.2)
    # heading mark: platform centre to joint 1
    jx, jy = x + geo["l0"] * c, y + geo["l0"] * s
    ax.plot([x, jx], [y, jy], color=color, ls=ls, lw=0.8)
    px, py, ang = [jx], [jy], th
    for j, L in enumerate(geo["links"]):
        ang += traj[p + "q%d" % (j + 1)][k]
        px.append(px[-1] + L * math.cos(ang))
        py.append(py[-1] + L * math.sin(ang))
    ax.plot(px, py, color=color, ls=ls, lw=2.0, marker="o", ms=2.5)


def fig_motion(traj, summary, params, path):
    L = beam_length(params)
    idx = snapshot_indices(traj, L)
    nr = n_robots(traj)
    geos = [robot_geometry(params, i) for i in range(nr)]
    fig, ax = plt.subplots(figsize=(7.0, 5.6))
    cmap = plt.get_cmap("viridis")
    colors = [cmap(v) for v in (0.0, 0.35, 0.6, 0.85)]
    for i in range(nr):
        ax.plot(traj["r%d.x" % (i + 1)], traj["r%d.y" % (i + 1)], color="0.6", lw=0.7,
                ls="-" if i == 0 else "--")
    ax.plot(traj["obj.x"], traj["obj.y"], color="k", lw=0.7, ls=":", label="object origin path")
    t = traj["t"]
    for n, k in enumerate(idx):
        col = colors[n]
        for i in range(nr):
            draw_robot(ax, traj, i, k, geos[i], col, "-" if i == 0 else "--")
        ox, oy, ph = traj["obj.x"][k], traj["obj.y"][k], traj["obj.phi"][k]
        dx, dy = 0.5 * L * math.cos(ph), 0.5 * L * math.sin(ph)
        ax.plot([ox - dx, ox + dx], [oy - dy, oy + dy], color=col, lw=4, alpha=0.55,
                solid_capstyle="butt", label="t = %.2f s" % t[k])
    goal = params.get("task", {}).get("goal")
    if goal:
        ax.plot([goal[0]], [goal[1]], "r+", ms=10, mew=1.5, label="goal $p_f$")
    names = " / ".join("%s %s" % (g["name"], "solid" if i == 0 else "dashed")
                       for i, g in enumerate(geos))
    ax.set_title("Motion (%s)\n%s" % (names, title_of(summary, params)), fontsize=9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fig_joints(traj, summary, params, path):
    nr = n_robots(traj)
    t = traj["t"]
    fig, axes = plt.subplots(nr, 1, figsize=(7.0, 2.6 * nr + 0.5), sharex=True, squeeze=False)
    cols = ["C0", "C1", "C2", "C3", "C4", "C5"]
    for i in range(nr):
        ax = axes[i, 0]
        geo = robot_geometry(params, i)
        for j in range(n_joints(traj, i)):
            ax.plot(t, traj["r%d.q%d" % (i + 1, j + 1)], color=cols[j], label="$q_{%d}$" % (j + 1))
        # limits: dashed for the first joint, dotted for the others (as in the paper)
        seen = set()
        for j, (lo, hi) in enumerate(geo["limits"]):
            key = (round(lo, 9), round(hi, 9))
            if key in seen:
                continue
            seen.add(key)
            for v in (lo, hi):
                ax.axhline(v, color="k", lw=0.8, ls="--" if j == 0 else ":")
        ax.set_ylabel("%s: q [rad]" % geo["name"])
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, loc="center right", ncol=3)
    axes[-1, 0].set_xlabel("t [s]")
    axes[0, 0].set_title("Arm joints (limits: -- joint 1, : joints 2, 3)\n%s"
                         % title_of(summary, params), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fig_torques(traj, summary, params, path):
    nr = n_robots(traj)
    t = traj["t"]
    fig, axes = plt.subplots(nr, 2, figsize=(9.0, 2.6 * nr + 0.5), sharex=True, squeeze=False)
    for i in range(nr):
        geo = robot_geometry(params, i)
        nu = n_torques(traj, i)
        nwheel = nu - len(geo["links"])
        lim = geo["torque_limits"]
        for col, rng, what in ((0, range(0, nwheel), "wheels"), (1, range(nwheel, nu), "joints")):
            ax = axes[i, col]
            for j in rng:
                ax.plot(t, traj["r%d.u%d" % (i + 1, j + 1)], color="C%d" % j,
                        label="$u_{%d}$" % (j + 1))
            if lim:
                seen = set()
                for j in rng:
                    if round(lim[j], 9) in seen:
                        continue
                    seen.add(round(lim[j], 9))
                    for v in (-lim[j], lim[j]):
                        ax.axhline(v, color="k", lw=0.8, ls="--" if col == 0 else ":")
            ax.set_ylabel("%s %s [Nm]" % (geo["name"], what))
            ax.grid(True, lw=0.3)
            ax.legend(fontsize=7, loc="upper right", ncol=3)
    for col in (0, 1):
        axes[-1, col].set_xlabel("t [s]")
    fig.suptitle("Torques (wheels u1, u2; joints u3..u5)%s\n%s"
                 % (", limits dashed/dotted" if any(robot_geometry(params, i)["torque_limits"]
                                                   for i in range(nr)) else "",
                    title_of(summary, params)), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fig_manip(traj, summary, params, path):
    t = traj["t"]
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7.0, 4.6), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 2]})
    ax.plot(t, traj["w_total"], color="k", lw=1.5, label="$w$ total (eq. 55)")
    ax.set_ylabel("total manipulability")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, loc="best")
    for i in range(n_robots(traj)):
        key = "r%d.w" % (i + 1)
        if key in traj:
            ax2.plot(t, traj[key], lw=1.0, ls="-" if i == 0 else "--", label="$w_%d$ (%s, eq. 22)"
                     % (i + 1, robot_geometry(params, i)["name"]))
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("per robot")
    ax2.grid(True, lw=0.3)
    ax2.legend(fontsize=7, loc="best")
    ax.set_title("Manipulability (%s measure)\n%s"
                 % (params.get("generator", {}).get("manipulability", "?"),
                    title_of(summary, params)), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


# ----------------------------------------------------------------------------- stats
def print_stats(traj, summary, params):
    print("run: %s" % title_of(summary, params))
    print("status %s, final_time_s %.3f, samples %d, t_last %.3f"
          % (summary.get("status"), summary["final_time_s"], len(traj["t"]), traj["t"][-1]))
    for i in range(n_robots(traj)):
        geo = robot_geometry(params, i)
        nu = n_torques(traj, i)
        umin = [traj["r%d.u%d" % (i + 1, j + 1)].min() for j in range(nu)]
        umax = [traj["r%d.u%d" % (i + 1, j + 1)].max() for j in range(nu)]
        print("  u%d (%s)  min = -[%s]  max = [%s]" % (
            i + 1, geo["name"], ", ".join("%.1f" % (-v + 0.0) for v in umin),
            ", ".join("%.1f" % (v + 0.0) for v in umax)))
        nq = n_joints(traj, i)
        qmin = [traj["r%d.q%d" % (i + 1, j + 1)].min() for j in range(nq)]
        qmax = [traj["r%d.q%d" % (i + 1, j + 1)].max() for j in range(nq)]
        print("  q%d (%s)  min = [%s]  max = [%s] rad" % (
            i + 1, geo["name"], ", ".join("%.3f" % v for v in qmin),
            ", ".join("%.3f" % v for v in qmax)))
    w = traj["w_total"]
    print("  w_total: start %.4f, min %.4f, max %.4f, end %.4f" % (w[0], w.min(), w.max(), w[-1]))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--scene", help="scene YAML (fallback when summary.json has no parameters)")
    ap.add_argument("--save", help="folder for the PNGs (default OUT_DIR/figures)")
    ap.add_argument("--prefix", default="", help="prefix of the PNG names")
    ap.add_argument("--only", default="motion,joints,torques,manip",
                    help="comma-separated subset of motion,joints,torques,manip")
    ap.add_argument("--stats", action="store_true", help="print min/max of q and u")
    args = ap.parse_args()

    traj, summary, params = load(args.out_dir, args.scene)
    if args.stats:
        print_stats(traj, summary, params)
        if not args.save:
            return
    fig_dir = args.save or os.path.join(args.out_dir, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    makers = {"motion": fig_motion, "joints": fig_joints, "torques": fig_torques, "manip": fig_manip}
    for kind in args.only.split(","):
        kind = kind.strip()
        if kind not in makers:
            sys.exit("unknown figure kind %r" % kind)
        path = os.path.join(fig_dir, "%s%s.png" % (args.prefix, kind))
        makers[kind](traj, summary, params, path)
        print("wrote %s (%d bytes)" % (path, os.path.getsize(path)))


if __name__ == "__main__":
    main()
