#!/usr/bin/python3
"""An H = 28, Γ = 3 pile: the solid half-space plates keep every disk (the run would stop naming
a disk that left the box), and no disk sinks below the plate by more than its radius beyond its
centre, i.e. every disk keeps part of itself above the plate surface (overlap < 2 a)."""
import json, subprocess, sys, tempfile, os

vtube = sys.argv[1]
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "tall")
    r = subprocess.run([vtube, "run", "-o", out, "--H", "28", "--gamma", "3", "--cycles", "100",
                        "-q"], capture_output=True, text=True)
    if r.returncode != 0:
        print("FAIL: run failed:", r.stderr)
        sys.exit(1)
    info = json.load(open(os.path.join(out, "run.json")))
    depth = info["max_plate_overlap_over_radius"]
    rows = open(os.path.join(out, "series.csv")).read().splitlines()[1:]
    ok = info["N"] == 140 and len(rows) == 100 * 100 and depth < 2.0
    print(f"N = {info['N']}, deepest plate overlap = {depth:.3f} radii, {len(rows)} samples")
    print("test_tall_pile:", "passed" if ok else "FAILED")
    sys.exit(0 if ok else 1)
