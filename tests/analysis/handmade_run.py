#!/usr/bin/python3
"""vtube analyze on a hand-made run directory (as another code would write it): f0 = 8 Hz,
50 samples per cycle, 120 cycles, columns in a different order with extra ones and no plate_y,
and a run.json with only freq and samples_per_cycle. Every number is recomputed here
independently with numpy from the documented rules (docs/analysis.md) and from the known
construction of R(t); outputs must be byte-identical on a second analysis.
usage: handmade_run.py VTUBE WORKDIR"""
import csv
import json
import os
import shutil
import subprocess
import sys

import numpy as np

vtube, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def rel(a, b):
    return abs(a - b) / (abs(b) if b != 0 else 1.0)


f0, spc, cycles = 8.0, 50, 120
fs = f0 * spc
n = spc * cycles
T = 1 / f0
t = 3.0 + np.arange(n) / fs  # starts after a transient, like vtube run
rng = np.random.default_rng(5)
Y = (0.7 + 0.4 * np.sin(2 * np.pi * f0 * t + 0.2) + 0.9 * np.sin(2 * np.pi * f0 / 2 * t + 1.0)
     + 0.25 * np.sin(2 * np.pi * f0 / 3 * t + 2.5) + 0.3 * np.sin(2 * np.pi * 1.37 * f0 * t)
     + 0.01 * rng.standard_normal(n))

# R(t): recompactions at known samples, intervals alternating 2T and 3T; flights are half sine
# bumps; rests are flat with small noise.
R = 0.2 + 0.003 * rng.random(n)
compact = []
i = 20
k = 0
while True:
    length = (2 if k % 2 == 0 else 3) * spc
    if i + length + 5 >= n:
        break
    fl = int(1.2 * spc)  # the same flight every time: tau is exactly 2T or 3T
    R[i:i + fl] += 1.5 * np.sin(np.pi * np.arange(fl) / fl) ** 0.5
    compact.append(i + fl)  # the first rest sample after the flight
    i += length
    k += 1
# a final flight so the last rest is a complete basin
R[i:i + 10] += np.linspace(0.5, 1.5, 10)

run = os.path.join(work, "run")
os.makedirs(run)
with open(os.path.join(run, "run.json"), "w") as fh:
    json.dump({"samples_per_cycle": spc, "freq": f0}, fh)
with open(os.path.join(run, "series.csv"), "w") as fh:
    fh.write("R,junk,Y,t\n")
    for j in range(n):
        fh.write(f"{R[j]!r},{j},{Y[j]!r},{t[j]!r}\n")

p = subprocess.run([vtube, "analyze", run], capture_output=True, text=True)
print(p.stdout, p.stderr)
if p.returncode != 0:
    print(f"FAILED: vtube analyze exited {p.returncode}", file=sys.stderr)
    sys.exit(1)
a = json.load(open(os.path.join(run, "analysis.json")))

# ---- spectrum, independently: periodic Hann, rfft, one-sided, scaled to the variance ----
y = Y - Y.mean()
w = 0.5 * (1 - np.cos(2 * np.pi * np.arange(n) / n))
X = np.fft.rfft(y * w)
c = np.full(X.size, 2.0)
c[0] = 1
if n % 2 == 0:
    c[-1] = 1
df = fs / n
P = c * np.abs(X) ** 2
P *= y.var() / (df * P.sum())
f = np.arange(X.size) * df
spec = np.loadtxt(os.path.join(run, "spectrum.csv"), delimiter=",", skiprows=1)
check(spec.shape == (X.size, 2), f"spectrum.csv shape {spec.shape}")
check(np.allclose(spec[:, 0], f, rtol=1e-12, atol=0), "spectrum.csv f column")
check(np.max(np.abs(spec[:, 1] - P)) <= 1e-9 * P.max(), "spectrum.csv P differs from numpy")
check(rel(spec[:, 1].sum() * df, Y.var()) < 1e-9, "sum P df != var Y")
hw = 0.05 * f0
total = P[1:].sum()


def share(fc):
    sel = (np.abs(f - fc) <= hw + 1e-9 * df) & (np.arange(f.size) >= 1)
    return P[sel].sum() / total


s = a["spectrum"]
for key, fc in [("share_f0", f0), ("share_f0_2", f0 / 2), ("share_f0_3", f0 / 3)]:
    check(rel(s[key], share(fc)) < 1e-9, f"{key}: {s[key]} vs numpy {share(fc)}")
floor = 0.1 * f0
kp = np.argmax(np.where((f >= floor) & (np.arange(f.size) >= 1), P, -1))
check(s["peak_freq"] == f[kp] or rel(s["peak_freq"], f[kp]) < 1e-12, f"peak {s['peak_freq']} vs {f[kp]}")
check(abs(s["peak_freq"] - f0 / 2) < 1e-9, f"peak {s['peak_freq']} is not f0/2")
sh = sorted([(share(f0), "1/1"), (share(f0 / 2), "1/2"), (share(f0 / 3), "1/3")], reverse=True)
dom = sh[0][1] if sh[0][0] >= 0.2 and sh[0][0] >= 2 * sh[1][0] else "none"
check(s["dominant"] == dom, f"dominant {s['dominant']} vs {dom}")
check(s["window"] == "hann" and s["band_halfwidth"] == hw, "spectrum parameters")

# ---- tau from the construction ----
tau_true = np.diff(t[compact])
tau_rows = list(csv.DictReader(open(os.path.join(run, "tau.csv"))))
tau = np.array([float(r["tau"]) for r in tau_rows])
ta = a["tau"]
check(ta["count"] == len(tau_true), f"tau count {ta['count']} vs {len(tau_true)} built")
check(len(tau) == ta["count"], "tau.csv rows != tau.count")
if len(tau) == len(tau_true):
    check(np.max(np.abs(tau - tau_true)) <= 1 / fs + 1e-12, f"tau differ by {np.max(np.abs(tau - tau_true))}")
    launch = np.array([float(r["t_launch"]) for r in tau_rows])
    check(np.max(np.abs(launch - t[compact[:-1]])) <= 1 / fs + 1e-12, "t_launch differ")
check(abs(ta["mean"] - tau_true.mean()) <= 1 / fs, f"tau mean {ta['mean']} vs {tau_true.mean()}")
check(rel(ta["mean_over_T"], ta["mean"] / T) < 1e-12, "mean_over_T")
check(rel(ta["mean"], tau.mean()) < 1e-12, "mean of tau.csv")
# Q from tau.csv by the documented histogram: round((max-min)/(T/20)) bins over [min, max]
L = tau.max() - tau.min()
nb = max(1, int(np.floor(L / (0.05 * T) + 0.5)))
cnt, edges = np.histogram(tau, bins=nb, range=(tau.min(), tau.max()))
width = L / nb
D = cnt / (len(tau) * width)
Dbar = (D * width).sum() / L
Q = np.sqrt(((D - Dbar) ** 2 * width).sum() / L)
check(rel(ta["Q"], Q) < 1e-9, f"Q {ta['Q']} vs numpy {Q}")
dt = np.loadtxt(os.path.join(run, "dtau.csv"), delimiter=",", skiprows=1, ndmin=2)
check(dt.shape[0] == nb and np.allclose(dt[:, 1], D, rtol=1e-9), "dtau.csv D differs")
check(np.allclose(dt[:, 0], 0.5 * (edges[:-1] + edges[1:]), rtol=1e-12), "dtau.csv bin centres")
# two deltas (2T and 3T, weights p and 1 - p) in the end bins of K = 20 bins of width w:
# Q^2 = (1/L)((p^2 + (1-p)^2)/w - 1/L), the closed form of the paper's formula
pw = np.mean(np.abs(tau_true - 2 * T) < 1e-9)
wq = T / 20
Qa = np.sqrt(((pw ** 2 + (1 - pw) ** 2) / wq - 1 / T) / T)
check(abs(L - T) < 1e-9 and nb == 20, f"tau range {L}, {nb} bins: expected T and 20")
check(rel(ta["Q"], Qa) < 1e-6, f"Q {ta['Q']} vs two-delta closed form {Qa}")

# ---- same input, same bytes ----
names = ["analysis.json", "spectrum.csv", "tau.csv", "dtau.csv"]
first = {nm: open(os.path.join(run, nm), "rb").read() for nm in names}
p = subprocess.run([vtube, "analyze", run], capture_output=True, text=True)
check(p.returncode == 0, "second analysis failed")
for nm in names:
    check(open(os.path.join(run, nm), "rb").read() == first[nm], f"{nm} changed on a second analysis")
check(sorted(os.listdir(run)) == sorted(names + ["run.json", "series.csv"]), f"extra files {os.listdir(run)}")

if failures:
    print("\n".join("FAILED " + x for x in failures), file=sys.stderr)
    sys.exit(1)
print("handmade_run: all checks passed")
