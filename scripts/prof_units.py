#!/usr/bin/env python3
"""Per-unit times from the developer profile of the engine (sim/vt_prof.h).

Usage: prof_units.py NAME=FILE [NAME=FILE ...]

Each FILE holds the vt_prof table that a -DVT_SIM_PROFILE build of vtube prints on stderr at
exit (VT_SIM_PROFILE=1). Prints, a column per NAME, each phase's time divided by the units it
works on (ns a touch, a list entry, a disk, a disk and a build; the threads' work summed) and its
share of the run's work: the table of docs/architecture.md, "Where the time goes". scripts/bench.sh
profile runs it.
"""
import re
import sys

# The phases this reader needs, by the names of vt_prof's header line.
PHASES = ["drift", "b-grid", "b-cand", "b-starts", "b-rows", "select", "ongoing", "edges",
          "totals", "outside"]


def read_table(path):
    """The counts, the phases' work (ms, summed over threads) and the per-step units."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    head = re.search(r"vt_prof: (\d+) steps .*?, (\d+) list builds", text)
    names = re.search(r"vt_prof: ms thread\s+(.*)\n", text)
    rows = re.findall(r"vt_prof: ms \d+\s+(.*?)\s+\(work/wait\)", text)
    units = re.findall(r"per step: ([\d.]+) disks, ([\d.]+) entries, ([\d.]+) touches", text)
    if not head or not names or not rows or len(units) != len(rows):
        raise ValueError("%s: no vt_prof table (a -DVT_SIM_PROFILE build run with "
                         "VT_SIM_PROFILE=1 prints it on stderr)" % path)
    columns = names.group(1).split()
    missing = [p for p in PHASES if p not in columns]
    if missing or any(len(r.split()) != len(columns) for r in rows):
        raise ValueError("%s: a vt_prof table of other columns than %s" % (path, " ".join(PHASES)))
    steps, builds = int(head.group(1)), int(head.group(2))
    work = dict.fromkeys(PHASES, 0.0)
    for cells in rows:
        for name, cell in zip(columns, cells.split()):
            if name in work:
                work[name] += float(cell.split("/")[0])
    disks, entries, touches = (sum(float(u[k]) for u in units) for k in range(3))
    if steps <= 0 or disks <= 0:
        raise ValueError("%s: a profile of no steps" % path)
    return steps, builds, work, disks, entries, touches


def per_unit(table):
    """The rows of the per-unit table, as (label, text) pairs, and the phases' shares."""
    steps, builds, w, d, e, t = table
    ns = 1e6  # ms to ns
    build = w["b-grid"] + w["b-cand"] + w["b-starts"] + w["b-rows"]
    total = sum(w.values())
    if not total > 0:
        raise ValueError("a profile of no time")

    def each(ms, units):
        return "%.2f" % (ms * ns / units) if units > 0 else "-"

    rows = [
        ("touches a disk a step (entries)", "%.2f (%.1f)" % (t / d, e / d)),
        ("steps between list builds", "%.1f" % (steps / builds) if builds else "-"),
        ("law of an ongoing contact, a touch", each(w["ongoing"], steps * t)),
        ("selection, a list entry", each(w["select"], steps * e)),
        ("totals, plates, kick, a disk", each(w["totals"], steps * d)),
        ("list build, a disk and a build", each(build, builds * d)),
        ("drift, a disk", each(w["drift"], steps * d)),
        ("all, a particle-step", each(total, steps * d)),
    ]
    shares = [
        ("drift", w["drift"]), ("list builds", build), ("selection", w["select"]),
        ("law of the ongoing contacts", w["ongoing"]), ("contacts that begin or end", w["edges"]),
        ("totals, plates, kick", w["totals"]), ("outside the step's phases", w["outside"]),
    ]
    return rows, [(k, "%.1f" % (100 * v / total)) for k, v in shares]


def main(argv):
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        sys.stdout.write(__doc__)
        return 0
    if len(argv) < 2 or any("=" not in a for a in argv[1:]):
        sys.stderr.write("usage: prof_units.py NAME=FILE [NAME=FILE ...]\n")
        return 2
    names, cols = [], []
    for arg in argv[1:]:
        name, path = arg.split("=", 1)
        try:
            cols.append(per_unit(read_table(path)))
        except (OSError, ValueError) as exc:
            sys.stderr.write("prof_units: %s: %s\n" % (name, exc))
            return 1
        names.append(name)
    for title, part in (("per unit, ns", 0), ("share of the run's work, %", 1)):
        print("%-36s" % title + "".join("%14s" % n for n in names))
        for r, (label, _) in enumerate(cols[0][part]):
            print("%-36s" % label + "".join("%14s" % c[part][r][1] for c in cols))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
