#!/usr/bin/env python3
"""scripts/prof_units.py on hand-made vt_prof tables (the format of sim/vt_prof.c's prof_print):
per-unit times and shares worked out by hand, two threads' work summed, columns found by their
names, and bad input refused.

Usage: test_prof_units.py REPO
"""
import os
import subprocess
import sys
import tempfile

REPO = sys.argv[1]
SCRIPT = os.path.join(REPO, "scripts", "prof_units.py")
NAMES = ["drift", "b-grid", "b-cand", "b-starts", "b-rows", "select", "ongoing", "edges",
         "totals", "outside"]
failures = 0


def check(ok, what):
    global failures
    if not ok:
        failures += 1
        print("FAIL: " + what)


def table(steps, builds, threads, names=NAMES):
    """vt_prof's text: threads is a list of (work ms per phase, (disks, entries, touches)), the
    phases in the order of names."""
    out = ["vt_prof: %d steps (0 of a team in turn on one thread), %d list builds" % (steps, builds),
           "vt_prof: ms %-8s" % "thread" + "".join(" %11s" % n for n in names) + " %11s" % "total"]
    for t, (ms, units) in enumerate(threads):
        out.append("vt_prof: ms %-8d" % t + "".join(" %5.0f/%-5.0f" % (v, 0) for v in ms) +
                   " %6.0f/%-6.0f (work/wait)" % (sum(ms), 0))
        out.append("vt_prof:    per step: %.0f disks, %.0f entries, %.0f touches, %.0f cross"
                   % (units + (0,)))
    return "\n".join(out) + "\n"


def run(*args):
    p = subprocess.run([sys.executable, SCRIPT] + list(args), capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def rows_of(stdout):
    """label -> the column texts, for both tables."""
    rows = {}
    for line in stdout.splitlines():
        label, cells = line[:36].strip(), line[36:].split()
        if label:
            rows[label] = cells
    return rows


with tempfile.TemporaryDirectory() as tmp:
    # One thread: 1000 steps, 100 builds, 10 disks, 20 entries, 5 touches a step. Phase ms:
    # drift 20, builds 10+20+5+15 = 50, select 40, ongoing 50, edges 10, totals 60, outside 20:
    # 250 ms. By hand: law 50e6 ns / (1000 * 5) = 10000 ns a touch; select 40e6 / 20000 = 2000;
    # totals 60e6 / 10000 = 6000; build 50e6 / (100 * 10) = 50000; drift 20e6 / 10000 = 2000;
    # all 250e6 / 10000 = 25000; shares 8, 20, 16, 20, 4, 24, 8 %.
    one = os.path.join(tmp, "one")
    with open(one, "w") as f:
        f.write("other stderr text\n" + table(1000, 100, [([20, 10, 20, 5, 15, 40, 50, 10, 60, 20],
                                                          (10, 20, 5))]))
    # Two threads, the same work split 12/8 and 3/2 ...: the sums of the two give the same.
    two = os.path.join(tmp, "two")
    with open(two, "w") as f:
        f.write(table(1000, 100, [([12, 6, 12, 5, 9, 24, 30, 6, 36, 12], (6, 12, 3)),
                                  ([8, 4, 8, 0, 6, 16, 20, 4, 24, 8], (4, 8, 2))]))
    # The one-thread table with its first two columns swapped: read by the header's names.
    swapped = os.path.join(tmp, "swapped")
    order = [1, 0] + list(range(2, len(NAMES)))
    with open(swapped, "w") as f:
        f.write(table(1000, 100, [([[20, 10, 20, 5, 15, 40, 50, 10, 60, 20][k] for k in order],
                                   (10, 20, 5))], [NAMES[k] for k in order]))
    rc, out, err = run("A=" + one, "B=" + two, "C=" + swapped)
    check(rc == 0, "three good tables: exit 0 (got %d, %s)" % (rc, err.strip()))
    r = rows_of(out)
    want = {
        "touches a disk a step (entries)": ["0.50", "(2.0)"],
        "steps between list builds": ["10.0"],
        "law of an ongoing contact, a touch": ["10000.00"],
        "selection, a list entry": ["2000.00"],
        "totals, plates, kick, a disk": ["6000.00"],
        "list build, a disk and a build": ["50000.00"],
        "drift, a disk": ["2000.00"],
        "all, a particle-step": ["25000.00"],
        "drift": ["8.0"], "list builds": ["20.0"], "selection": ["16.0"],
        "law of the ongoing contacts": ["20.0"], "contacts that begin or end": ["4.0"],
        "totals, plates, kick": ["24.0"], "outside the step's phases": ["8.0"],
    }
    for label, cells in want.items():
        check(r.get(label) == cells * 3, "%s: %s, want %s in every column"
              % (label, r.get(label), cells))
    check(r.get("per unit, ns") == ["A", "B", "C"], "the columns are named A, B and C")
    # Refused: no table, a missing file, no argument, an argument without NAME=.
    empty = os.path.join(tmp, "empty")
    open(empty, "w").close()
    rc, out, err = run("X=" + empty)
    check(rc == 1 and "no vt_prof table" in err, "a file without a table: exit 1 and why")
    noedges = os.path.join(tmp, "noedges")
    with open(noedges, "w") as f:
        f.write(table(1000, 100, [([1] * 9, (10, 20, 5))], [n for n in NAMES if n != "edges"]))
    rc, out, err = run("X=" + noedges)
    check(rc == 1 and "other columns" in err, "a table without the edges column: exit 1 and why")
    rc, out, err = run("X=" + os.path.join(tmp, "missing"))
    check(rc == 1 and "prof_units:" in err, "a missing file: exit 1 and why")
    idle = os.path.join(tmp, "idle")
    with open(idle, "w") as f:
        f.write(table(1000, 100, [([0] * 10, (10, 20, 5))]))
    rc, out, err = run("X=" + idle)
    check(rc == 1 and "no time" in err, "a table of no time: exit 1 and why")
    rc, out, err = run("--help")
    check(rc == 0 and "Usage" in out, "--help: the usage, exit 0")
    check(run()[0] == 2, "no argument: exit 2")
    check(run(one)[0] == 2, "an argument without NAME=: exit 2")

print("prof_units: %d failure(s)" % failures)
sys.exit(1 if failures else 0)
