#!/usr/bin/python3
"""`vtube movie` runs the helper program vtube-movie (cli/helper_exec.c), the only program
linked with libav.

usage: test_helper.py CMAKE BUILD_DIR WORK

  - vtube itself needs no libav library (its ELF NEEDED list), vtube-movie does;
  - installed with `cmake --install BUILD_DIR --prefix WORK/prefix`, the installed vtube encodes
    a real (tiny) run into a GIF through the installed helper, also when called through a
    symbolic link, and passes the helper's exit codes through (a usage error is 2);
  - a vtube copied alone elsewhere says which program it lacks and where it looked (exit 1),
    and its other commands still work;
  - vtube-movie run by hand says what it is (exit 2).
"""
import os
import shutil
import subprocess
import sys

CMAKE, BUILD, WORK = sys.argv[1:4]
fails = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        fails.append(what)


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, **kw)


def needed(path):
    out = run(["readelf", "-d", path]).stdout
    return [line.split("[", 1)[1].rstrip("]") for line in out.splitlines() if "(NEEDED)" in line]


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
prefix = os.path.join(WORK, "prefix")
r = run([CMAKE, "--install", BUILD, "--prefix", prefix])
check(r.returncode == 0, "cmake --install into a fresh prefix: " + r.stderr.strip()[-300:])
vtube = os.path.join(prefix, "bin", "vtube")
helper = os.path.join(prefix, "libexec", "vtube", "vtube-movie")
check(os.access(vtube, os.X_OK) and os.access(helper, os.X_OK),
      "installed bin/vtube and libexec/vtube/vtube-movie")

libs = needed(vtube)
check(libs and not any(l.startswith("libav") or l.startswith("libsw") for l in libs),
      "vtube needs no libav library: " + " ".join(libs))
check(any(l.startswith("libavcodec") for l in needed(helper)), "vtube-movie needs libavcodec")

# A tiny real run with frames, then a GIF through the installed pair.
run_dir = os.path.join(WORK, "run")
r = run([vtube, "run", "-o", run_dir, "-q", "--H", "2", "--transient", "0", "--cycles", "2",
         "--frames-per-cycle", "6", "--settle-time", "0.2"])
check(r.returncode == 0, "installed vtube run: " + r.stderr.strip()[-300:])
gif = os.path.join(WORK, "m.gif")
r = run([vtube, "movie", run_dir, "-o", gif, "--size", "320x180", "-q"])
check(r.returncode == 0 and open(gif, "rb").read(6) in (b"GIF89a", b"GIF87a"),
      "installed vtube movie writes a GIF: " + r.stderr.strip()[-300:])
link = os.path.join(WORK, "vt-link")
os.symlink(vtube, link)
r = run([link, "movie", "--help"])
check(r.returncode == 0 and r.stdout.startswith("usage: vtube movie"),
      "through a symbolic link: vtube movie --help")
r = run([vtube, "help", "movie"])
check(r.returncode == 0 and r.stdout.startswith("usage: vtube movie"), "vtube help movie")
r = run([vtube, "movie", run_dir, "-o", gif, "--fps", "0"])
check(r.returncode == 2 and "--fps" in r.stderr, "a usage error of the helper exits 2")
r = run([vtube, "movie", os.path.join(WORK, "none"), "-o", gif])
check(r.returncode == 1 and r.stderr.startswith("vtube: error:"),
      "a failure of the helper exits 1 with 'vtube: error:'")

# vtube alone: the reason, the places looked in, and the other commands unaffected.
alone = os.path.join(WORK, "alone")
os.makedirs(alone)
shutil.copy2(vtube, alone)
r = run([os.path.join(alone, "vtube"), "movie", run_dir, "-o", gif, "--force"])
check(r.returncode == 1 and "vtube-movie" in r.stderr and "not installed" in r.stderr
      and os.path.join(alone, "vtube-movie") in r.stderr,
      "vtube without its helper names it and where it looked: " + r.stderr.strip())
r = run([os.path.join(alone, "vtube"), "--version"])
check(r.returncode == 0 and r.stdout.startswith("vtube "), "vtube alone still runs other commands")

r = run([helper])
check(r.returncode == 2 and "vtube movie" in r.stderr, "vtube-movie by hand says what it is")

print("%d failed" % len(fails))
sys.exit(1 if fails else 0)
