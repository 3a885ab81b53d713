#!/usr/bin/python3
"""The paper: "The resulting D(tau) seems to be insensitive to small variation of the cutoff."
Checked on a simulated H = 12 pile (Gamma = 2, f = 10 Hz, 200 cycles, seed 1) with the default
(normalized) cutoff rule at 0.15 and at 0.25. "Insensitive" means here (docs/analysis.md):
  - both keep at least half of the intervals between recompactions (else there is no D(tau));
  - the mean tau differs by at most 5 % and Q by at most 20 %;
  - the two normalised histograms, on a common grid of T/20 bins, differ in L1 distance
    (integral |D1 - D2| dtau, at most 2) by at most 0.2.
Q is also recomputed here from tau.csv with numpy (the documented histogram rule). The literal
rule at the same cutoffs is printed for information (it is not insensitive for this pile).
usage: cutoff_insensitive.py VTUBE WORKDIR"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np

vtube, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
run = os.path.join(work, "H12")
p = subprocess.run([vtube, "run", "-o", run, "--H", "12", "--gamma", "2", "--freq", "10",
                    "--cycles", "200", "--seed", "1"], capture_output=True, text=True)
if p.returncode != 0:
    print(f"FAILED: vtube run exited {p.returncode}: {p.stderr}", file=sys.stderr)
    sys.exit(1)
T = 0.1
SPC = 100  # samples per cycle of the run (vtube run default)
failures = []


def analyse(cutoff, rule):
    p = subprocess.run([vtube, "analyze", run, "--cutoff", str(cutoff), "--cutoff-rule", rule],
                       capture_output=True, text=True)
    if p.returncode != 0:
        failures.append(f"analyze {cutoff} {rule}: exit {p.returncode}: {p.stderr}")
        return None, None
    a = json.load(open(os.path.join(run, "analysis.json")))
    tau = np.loadtxt(os.path.join(run, "tau.csv"), delimiter=",", skiprows=1, ndmin=2)
    tau = tau[:, 1] if tau.size else np.array([])
    return a["tau"], tau


def q_numpy(tau):
    # the documented rule: bins over [min, max], a value's bin from its whole sample count
    L = tau.max() - tau.min()
    nb = max(1, int(np.floor(L / (0.05 * T) + 0.5)))
    ds = T / SPC
    k = np.rint((tau - tau.min()) / ds).astype(np.int64)
    K = int(round(L / ds))
    cnt = np.bincount(np.minimum(k * nb // K, nb - 1), minlength=nb)
    w = L / nb
    D = cnt / (len(tau) * w)
    Dbar = (D * w).sum() / L
    return np.sqrt(((D - Dbar) ** 2 * w).sum() / L)


res = {}
for rule in ("normalized", "literal"):
    for c in (0.15, 0.25):
        res[(rule, c)] = analyse(c, rule)
        a, tau = res[(rule, c)]
        if a is not None:
            print(f"{rule:10s} cutoff {c}: {a['count']} of {a['intervals']} kept, "
                  f"tau/T {a['mean_over_T']}, Q {a['Q']}")

(a1, t1), (a2, t2) = res[("normalized", 0.15)], res[("normalized", 0.25)]
if a1 is not None and a2 is not None:
    for a, t, c in ((a1, t1, 0.15), (a2, t2, 0.25)):
        if a["count"] < 0.5 * a["intervals"] or a["count"] < 20:
            failures.append(f"cutoff {c}: only {a['count']} of {a['intervals']} intervals kept")
        elif abs(a["Q"] - q_numpy(t)) > 1e-9 * abs(q_numpy(t)):
            failures.append(f"cutoff {c}: Q {a['Q']} but numpy gives {q_numpy(t)} from tau.csv")
    if not failures:
        dm = abs(a1["mean"] - a2["mean"]) / a2["mean"]
        dq = abs(a1["Q"] - a2["Q"]) / a2["Q"]
        lo, hi = min(t1.min(), t2.min()), max(t1.max(), t2.max())
        w = 0.05 * T
        edges = lo + w * np.arange(int(np.ceil((hi - lo) / w)) + 2)
        D1, _ = np.histogram(t1, bins=edges, density=True)
        D2, _ = np.histogram(t2, bins=edges, density=True)
        l1 = np.abs(D1 - D2).sum() * w
        print(f"normalized 0.15 vs 0.25: mean tau differs by {100 * dm:.2f} %, Q by {100 * dq:.2f} %, "
              f"L1 distance of D(tau) {l1:.4f}")
        if dm > 0.05:
            failures.append(f"mean tau differs by {100 * dm:.2f} % (> 5 %)")
        if dq > 0.20:
            failures.append(f"Q differs by {100 * dq:.2f} % (> 20 %)")
        if l1 > 0.2:
            failures.append(f"L1 distance of D(tau) {l1:.4f} (> 0.2)")

if failures:
    print("\n".join("FAILED " + x for x in failures), file=sys.stderr)
    sys.exit(1)
print("cutoff_insensitive: D(tau) is insensitive to the cutoff (normalized rule, 0.15 vs 0.25)")
