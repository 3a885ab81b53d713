"""vtube export --xyz: parse the extended XYZ with an independent reader and compare counts and
values with the frames read straight from frames.vtf by tests/render/vtf.py.

usage: export_test.py VTUBE SYNTH WORKDIR"""
import os
import shlex
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vtf  # noqa: E402

vtube, synth, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
run = os.path.join(work, "run")
os.makedirs(run)
vtf_path = os.path.join(run, "frames.vtf")
subprocess.run([synth, vtf_path, "3", "2", "10"], check=True)  # H=3, 2 cycles, 10 per cycle
h, frames = vtf.read(vtf_path)
assert len(frames) == 21, len(frames)

failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
        print("FAIL", msg)


def parse_xyz(path):
    """Extended XYZ: count line, key=value comment line, one line per atom."""
    out = []
    lines = open(path).read().splitlines()
    i = 0
    while i < len(lines):
        n = int(lines[i])
        info = dict(
            (kv.split("=", 1)[0], kv.split("=", 1)[1].strip('"')) for kv in shlex.split(lines[i + 1])
        )
        rows = [lines[i + 2 + j].split() for j in range(n)]
        out.append((info, rows))
        i += 2 + n
    return out


def close(a, b, tol=1e-8):
    return abs(a - b) <= tol * max(1.0, abs(b))


for every in (1, 4):
    xyz = os.path.join(work, "out%d.xyz" % every)
    p = subprocess.run([vtube, "export", run, "--xyz", xyz, "--every", str(every)],
                       capture_output=True, text=True)
    check(p.returncode == 0, "export exit %d: %s" % (p.returncode, p.stderr))
    recs = parse_xyz(xyz)
    want = list(range(0, len(frames), every))
    check(len(recs) == len(want), "every %d: %d frames, expected %d" % (every, len(recs), len(want)))
    props = "species:S:1:pos:R:3:radius:R:1:velo:R:3:theta:R:1:omega:R:1:layer:I:1"
    for (info, rows), k in zip(recs, want):
        f = frames[k]
        check(info["Properties"] == props, "Properties %s" % info["Properties"])
        check(info["pbc"] == "T F F", "pbc")
        lat = [float(v) for v in info["Lattice"].split()]
        check(close(lat[0], h["width"]) and close(lat[4], h["box_height"]), "Lattice %s" % lat)
        check(close(float(info["Time"]), f["t"]), "Time %s vs %g" % (info["Time"], f["t"]))
        check(close(float(info["plate_y"]), f["plate_y"]), "plate_y")
        check(int(info["step"]) == f["step"], "step")
        check(len(rows) == h["n"], "atoms %d vs %d" % (len(rows), h["n"]))
        for i, r in enumerate(rows):
            check(r[0] == "Ar", "species")
            vals = [float(v) for v in r[1:10]]
            expect = [f["x"][i], f["y"][i], 0.0, h["radius"][i], f["vx"][i], f["vy"][i], 0.0,
                      f["theta"][i], f["omega"][i]]
            check(all(close(a, b) for a, b in zip(vals, expect)),
                  "frame %d disk %d: %s vs %s" % (k, i, vals, expect))
            check(int(r[10]) == h["layer"][i], "layer")
            if len(failures) > 20:
                sys.exit(1)

# no temporary file is left beside the output, and a failed write leaves nothing
left = [f for f in os.listdir(work) if "partial" in f]
check(not left, "temporary files left: %s" % left)
p = subprocess.run([vtube, "export", run, "--xyz", "/nonexistent-dir/x.xyz"], capture_output=True,
                   text=True)
check(p.returncode == 1 and "cannot create" in p.stderr, "unwritable: %d %s" % (p.returncode, p.stderr))
p = subprocess.run([vtube, "export", run], capture_output=True, text=True)
check(p.returncode == 2, "missing --xyz: exit %d" % p.returncode)

if failures:
    sys.exit(1)
print("export: all checks passed")
