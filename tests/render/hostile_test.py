"""Frame files no run writes but whose checksums are valid (so the reader accepts them), fed to
vtube render and vtube movie: each must end promptly with exit 1 and a message naming the bad
value, never hang or overflow a buffer (the ASan build runs this too). Regression tests of
issue 11's fuzzing finds:
  - three frames 2^55 s apart: the movie plan's count overflowed its allocation;
  - a frame time with t f >= 2^53: the chart's cycle loop stopped advancing;
  - a layer index 0xFFFFFFFE in the header: the legend walked 2^32 layers;
  - a velocity beyond FLT_MAX with --color speed: the colour scale became infinite and the
    legend's tick loop never ended;
  - non-finite positions, radii and widths;
and of later CI fuzzing:
  - a box 1e-304 cm wide: the 2-pixel floor of the cell's width scaled its disks to 1e302
    pixels, and cairo_arc ran for minutes.

usage: hostile_test.py VTUBE SYNTH WORKDIR"""
import copy
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vtf  # noqa: E402

vtube, synth, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
        print("FAIL", msg)


good = os.path.join(work, "good.vtf")
subprocess.run([synth, good, "2", "1", "8"], check=True)  # 10 disks, 9 frames
H, FR = vtf.read(good)
check(len(FR) == 9 and H["n"] == 10, "synthetic run: %d frames of %d disks" % (len(FR), H["n"]))


def variant(name, edit_header=None, edit_frames=None):
    h, fr = copy.deepcopy(H), copy.deepcopy(FR)
    h["radius"], h["layer"] = list(h["radius"]), list(h["layer"])
    for f in fr:
        for name in ("x", "y", "theta", "vx", "vy", "omega"):
            f[name] = list(f[name])
    if edit_header:
        edit_header(h)
    if edit_frames:
        fr = edit_frames(fr)
    path = os.path.join(work, name + ".vtf")
    vtf.write(path, h, fr)
    return path


def expect_refusal(path, args, words, what):
    """Every command on path exits 1 within the timeout, naming words, writing nothing."""
    for cmd, out in (("render", os.path.join(work, what + "_png")),
                     ("movie", os.path.join(work, what + ".mp4"))):
        try:
            p = subprocess.run([vtube, cmd, path, "-o", out, "--size", "320x180"] + args,
                               capture_output=True, text=True, timeout=30)
        except subprocess.TimeoutExpired:
            check(False, "%s %s: hangs" % (what, cmd))
            continue
        check(p.returncode == 1, "%s %s: exit %d (%s)" % (what, cmd, p.returncode, p.stderr))
        check(all(w in p.stderr for w in words), "%s %s: message %r lacks %s" % (
            what, cmd, p.stderr.strip(), words))
        check("AddressSanitizer" not in p.stderr and "runtime error" not in p.stderr,
              "%s %s: sanitizer report" % (what, cmd))
        left = os.listdir(out) if os.path.isdir(out) else ([out] if os.path.exists(out) else [])
        check(not left, "%s %s left %s" % (what, cmd, left))


# the good file renders (the variants below differ from it in one value)
p = subprocess.run([vtube, "render", good, "-o", os.path.join(work, "good_png"), "--size",
                    "320x180", "-q"], capture_output=True, text=True, timeout=60)
check(p.returncode == 0 and len(os.listdir(os.path.join(work, "good_png"))) == 9,
      "good file: exit %d %s" % (p.returncode, p.stderr))


def far_apart(fr):
    fr = fr[:3]
    for k, f in enumerate(fr):
        f["t"] = float(k) * 2.0 ** 55
    return fr


# the plan first (--slowmo 1 asks for 2^56 / (1/(f fpc)) frames), then the scene
path = variant("apart", edit_frames=far_apart)
p = subprocess.run([vtube, "movie", path, "-o", os.path.join(work, "apart.mp4"), "--slowmo", "1",
                    "--force"], capture_output=True, text=True, timeout=30)
check(p.returncode == 1 and "more than 1000000" in p.stderr, "frames 2^55 s apart: exit %d %s" % (
    p.returncode, p.stderr))
expect_refusal(path, [], ["drive cycle"], "apart")


def late(fr):
    fr[4]["t"] = 2.0 ** 53 / H["freq"] * 1.5
    return fr


expect_refusal(variant("late", edit_frames=late), [], ["drive cycle"], "late")
expect_refusal(variant("layer", edit_header=lambda h: h["layer"].__setitem__(3, 0xFFFFFFFE)),
               [], ["layer 4294967294"], "layer")


def fast(fr):
    # a fifth of the samples beyond FLT_MAX: the 99th percentile of |v| itself was infinite
    for f in fr[2:4]:
        f["vx"] = [1e39] * len(f["vx"])
    return fr


expect_refusal(variant("fast", edit_frames=fast), ["--color", "speed"], ["vx = 1e+39"], "fast")


def fast_one(fr):
    fr[2]["vx"][0] = 1e39
    return fr


# one such value alone, without --color speed, is refused all the same
expect_refusal(variant("fast1", edit_frames=fast_one), [], ["vx = 1e+39"], "fast1")


def nan_y(fr):
    fr[1]["y"][0] = float("nan")
    return fr


expect_refusal(variant("nan", edit_frames=nan_y), [], ["y = nan"], "nan")
expect_refusal(variant("radius", edit_header=lambda h: h["radius"].__setitem__(0, float("inf"))),
               [], ["radius inf"], "radius")
expect_refusal(variant("width", edit_header=lambda h: h.__setitem__("width", -1.0)), [],
               ["width -1"], "width")


def in_view(fr):
    """Every disk at x = 0 and on the lab frame's lower edge (1.5 largest radii below the
    plate), so that the disks the narrow box scales up cross the picture."""
    below = 1.5 * max(H["radius"])
    for f in fr:
        f["x"] = [0.0] * len(f["x"])
        f["y"] = [f["plate_y"] - below] * len(f["y"])
    return fr


expect_refusal(variant("narrow", edit_header=lambda h: h.__setitem__("width", 3.6e-304),
                       edit_frames=in_view), [],
               ["3.6e-304 cm wide", "narrower than its largest disk"], "narrow")

if failures:
    sys.exit(1)
print("hostile frames: all checks passed")
