#!/usr/bin/python3
"""Print, claim by claim, the numbers figures/README.md quotes, from a sweep directory made by
scripts/reproduce-figures.sh.

usage: figures/claims.py SWEEP
"""
import csv
import json
import math
import os
import sys

import numpy as np


def load(sweep):
    with open(os.path.join(sweep, "summary.csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("H", "N", "seed", "cycles"):
            r[k] = int(r[k])
        for k in ("gamma", "freq", "share_f0", "share_f0_2", "share_f0_3", "tau_mean",
                  "tau_mean_over_T", "Q", "peak_freq"):
            r[k] = float(r[k])
    return rows


def physics(variant):
    keep = [t for t in variant.split("_") if t and not any(
        t.startswith(p) and (t[len(p):] == "" or t[len(p):][0].isdigit())
        for p in ("c", "tr", "spc", "fr", "frall"))]
    return "_".join(keep)


def points(rows, gamma, freq=10.0, phys=""):
    """H -> list of runs (seeds) of the longest recording, as vtube figure chooses."""
    by = {}
    for r in rows:
        if r["id"][0] != "H" or r["gamma"] != gamma or r["freq"] != freq:
            continue
        if physics(r["variant"]) != phys:
            continue
        by.setdefault(r["H"], []).append(r)
    out = {}
    for H, rs in by.items():
        best = max(rs, key=lambda r: (r["cycles"], -len(r["variant"])))
        out[H] = [r for r in rs if r["variant"] == best["variant"]]
    return dict(sorted(out.items()))


def mean(rs, key):
    v = [r[key] for r in rs if not math.isnan(r[key])]
    return (float(np.mean(v)) if v else float("nan"),
            float(np.std(v, ddof=1)) if len(v) > 1 else float("nan"))


def mode(rs):
    c = {}
    for r in rs:
        c[r["dominant"]] = c.get(r["dominant"], 0) + 1
    m = max(c.values())
    return [k for k in ("1/1", "1/2", "1/3", "none") if c.get(k) == m][0], m, len(rs)


def local_maxima(pts, key):
    Hs = sorted(pts)
    q = {H: mean(pts[H], key)[0] for H in Hs}
    out = []
    for i, H in enumerate(Hs):
        left = q[Hs[i - 1]] if i > 0 else -1
        right = q[Hs[i + 1]] if i + 1 < len(Hs) else -1
        if q[H] >= left and q[H] >= right:
            out.append((H, q[H]))
    return sorted(out, key=lambda t: -t[1])


def report_gamma(rows, gamma, phys="", freq=10.0):
    pts = points(rows, gamma, freq, phys)
    if not pts:
        print("Gamma = %g f = %g %s: no runs" % (gamma, freq, phys))
        return
    seeds = max(len(v) for v in pts.values())
    print("## Gamma = %g, f = %g Hz %s (%d H values, %d seeds)" % (gamma, freq, phys, len(pts),
                                                                  seeds))
    print("H  dominant(count/seeds)  share_f0  share_f0/2  share_f0/3  tau/T (sd)  Q (sd)")
    for H, rs in pts.items():
        d, c, n = mode(rs)
        print("%2d  %-4s %d/%d  %.2f  %.2f  %.2f  %.2f (%.2f)  %.1f (%.1f)" % (
            H, d, c, n, mean(rs, "share_f0")[0], mean(rs, "share_f0_2")[0],
            mean(rs, "share_f0_3")[0], *mean(rs, "tau_mean_over_T"), *mean(rs, "Q")))
    lm = local_maxima(pts, "Q")
    print("local maxima of Q (H, Q), highest first:", ", ".join("%d (%.1f)" % t for t in lm[:6]))
    tau = [mean(rs, "tau_mean_over_T")[0] for rs in pts.values()]
    print("tau/T > 1.05 for %d of %d H" % (sum(t > 1.05 for t in tau if not math.isnan(t)),
                                          len(tau)))
    for m in ("1/2", "1/3"):
        t = [mean(rs, "tau_mean_over_T")[0] for rs in pts.values() if mode(rs)[0] == m]
        if t:
            print("mean tau/T where %s dominates: %.2f (range %.2f-%.2f, %d H)" % (
                m, np.mean(t), min(t), max(t), len(t)))
    print()


def single(sweep, rows):
    print("## single particle")
    for g in (2.0, 3.0):
        rs = [r for r in rows if r["id"].startswith("N1_") and r["gamma"] == g and
              physics(r["variant"]) == "sd0"]  # radius 0.1, as vtube figure single uses
        if not rs:
            continue
        d = os.path.join(sweep, "runs", max(rs, key=lambda r: r["cycles"])["id"])
        run = json.load(open(os.path.join(d, "run.json")))
        a, f = run["radius_drawn"]["mean"], run["freq"]
        data = np.genfromtxt(os.path.join(d, "series.csv"), delimiter=",", names=True)
        gap = data["Y"] - data["plate_y"] - a
        t = data["t"]
        up = np.where((gap[:-1] <= 0) & (gap[1:] > 0))[0]
        dn = np.where((gap[:-1] > 0) & (gap[1:] <= 0))[0]
        tu = t[up] + (t[up + 1] - t[up]) * (-gap[up]) / (gap[up + 1] - gap[up])
        td = t[dn] + (t[dn + 1] - t[dn]) * gap[dn] / (gap[dn] - gap[dn + 1])
        fl = [x - u for u in tu for x in td[td > u][:1]]
        ph = np.degrees(np.arcsin(1 / g))
        print("Gamma = %g: take-off %.1f deg (sd %.2f), flight %.1f ms, %d flights; rigid "
              "take-off %.1f deg" % (g, np.mean((tu * f % 1) * 360), np.std((tu * f % 1) * 360),
                                      1e3 * np.mean(fl), len(fl), ph))
    print()


def rt(sweep, rows):
    print("## R(t) at H = 12, Gamma = 2")
    for f in (10.0, 20.0, 100.0):
        rs = [r for r in rows if r["id"].startswith("H12_") and r["gamma"] == 2 and
              r["freq"] == f and physics(r["variant"]) == ""]
        if not rs:
            continue
        r = max(rs, key=lambda r: r["cycles"])
        data = np.genfromtxt(os.path.join(sweep, "runs", r["id"], "series.csv"), delimiter=",",
                             names=True)
        print("f = %g Hz: R mean %.3f cm, R s.d. over time %.3f cm, Y s.d. %.3f cm, "
              "A f = %.2f cm/s" % (f, data["R"].mean(), data["R"].std(), data["Y"].std(),
                                   2 * 981 / (2 * math.pi * f) ** 2 * f))
    print()


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sweep = sys.argv[1]
    rows = load(sweep)
    for g in (2.0, 3.0, 4.0, 5.0):
        report_gamma(rows, g)
    report_gamma(rows, 2.0, freq=20.0)
    report_gamma(rows, 2.0, phys="e0.8")
    rt(sweep, rows)
    single(sweep, rows)


if __name__ == "__main__":
    main()
