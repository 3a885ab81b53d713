#!/usr/bin/python3
"""Runs that survive: a run killed (SIGKILL, SIGINT, SIGTERM) at any moment and resumed, and a
run extended, give series.csv and frames.vtf byte-identical to one uninterrupted run of the same
length, with both shear laws, with and without frames; a corrupt checkpoint, one of another
vtube and misuses are refused with the reason, nothing changed.

usage: test_resume.py VTUBE WORKDIR"""
import os, shutil, signal, struct, subprocess, sys, time, zlib

vtube, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
fails = []


def check(cond, msg):
    if not cond:
        fails.append(msg)
        print("FAIL", msg)


def run(args, ok=(0,)):
    p = subprocess.run([vtube] + args, capture_output=True, text=True)
    if p.returncode not in ok:
        print("unexpected exit %d: vtube %s\n%s" % (p.returncode, " ".join(args), p.stderr))
        sys.exit(1)
    return p


def same(a, b, names):
    for n in names:
        x, y = os.path.join(a, n), os.path.join(b, n)
        if not (os.path.exists(x) and os.path.exists(y)) or open(x, "rb").read() != open(y, "rb").read():
            return False
    return True


def first_checkpoint(d, p):
    """Wait until the run in d has written its first checkpoint (when settling ends), so that a
    timed kill always leaves one however slow the machine (killing while settling leaves none:
    that run starts again, 'vtube resume' says so)."""
    ck = os.path.join(d, "checkpoint.vtc")
    while not os.path.exists(ck) and p.poll() is None:
        time.sleep(0.001)


def driven_length(d, opts):
    """Seconds from the first checkpoint (settling over) to the end of one run like the killed
    ones: the delays below are fractions of it, so each signal lands inside the drive."""
    p = subprocess.Popen([vtube, "run", "-o", d, "-q", "--checkpoint-every", "3"] + opts,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first_checkpoint(d, p)
    t0 = time.time()
    p.wait()
    if p.returncode != 0:
        print("unexpected exit %d of the timing run" % p.returncode)
        sys.exit(1)
    return time.time() - t0


def killed_then_resumed(name, opts, sig, delay, outputs, ref):
    d = os.path.join(work, name)
    p = subprocess.Popen([vtube, "run", "-o", d, "-q", "--checkpoint-every", "3"] + opts,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    first_checkpoint(d, p)
    time.sleep(delay)
    p.send_signal(sig)
    err = p.communicate()[1]
    if p.returncode == 0 or os.path.exists(os.path.join(d, "run.json")):
        # The signal came after the run had written its end (run.json is its last file): a
        # complete run, however the process then exited; nothing to resume.
        print("  %s: finished before the signal (delay %.2f s, exit %d): nothing to resume"
              % (name, delay, p.returncode))
        run(["analyze", d, "-q"])
    else:
        check(not os.path.exists(os.path.join(d, "run.json")), "%s: run.json after a kill" % name)
        if sig != signal.SIGKILL:
            check("vtube resume" in err, "%s: the message does not say how to go on: %s" % (name, err))
        a = run(["analyze", d], ok=(1,))
        check("vtube resume" in a.stderr, "%s: analyze of an interrupted run: %s" % (name, a.stderr))
        run(["resume", d, "-q"])
    check(same(d, ref, outputs), "%s: resumed outputs differ from the uninterrupted run" % name)


def killed_at_first_checkpoint(name, opts, outputs, ref):
    """SIGKILL as soon as the checkpoint written when settling ends appears: a resume from
    that point, before the drive's first step, must continue bit for bit too."""
    d = os.path.join(work, name)
    ck = os.path.join(d, "checkpoint.vtc")
    p = subprocess.Popen([vtube, "run", "-o", d, "-q", "--checkpoint-every", "1000"] + opts,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first_checkpoint(d, p)
    p.send_signal(signal.SIGKILL)
    p.wait()
    check(os.path.exists(ck), "%s: no checkpoint after settling" % name)
    if not os.path.exists(os.path.join(d, "run.json")):
        r = subprocess.run([vtube, "resume", d, "-q"], capture_output=True, text=True)
        check(r.returncode == 0, "%s: resume from the settled checkpoint: %s" % (name, r.stderr))
    check(same(d, ref, outputs), "%s: resumed outputs differ from the uninterrupted run" % name)


# Two plans: frames and the default law; no frames and the paper's literal law.
plans = [("frames", ["--H", "28", "--cycles", "120", "--frames-per-cycle", "8"],
          ["series.csv", "frames.vtf"]),
         ("literal", ["--H", "20", "--gamma", "3", "--cycles", "120", "--shear", "literal"],
          ["series.csv"])]
for name, opts, outputs in plans:
    ref = os.path.join(work, name + "_ref")
    run(["run", "-o", ref, "-q"] + opts)
    length = driven_length(os.path.join(work, name + "_timing"), opts)
    for k, (sig, frac) in enumerate([(signal.SIGKILL, 0.25), (signal.SIGKILL, 0.6),
                                     (signal.SIGINT, 0.45), (signal.SIGTERM, 0.8)]):
        killed_then_resumed("%s_kill%d" % (name, k), opts, sig, frac * length, outputs, ref)
    killed_at_first_checkpoint(name + "_settled", opts, outputs, ref)
    # A resume that is itself killed, then resumed again.
    d = os.path.join(work, name + "_twice")
    for delay in (0.3, 0.3):
        args = ["run", "-o", d, "-q", "--checkpoint-every", "2"] + opts if not os.path.exists(d) \
            else ["resume", d, "-q"]
        p = subprocess.Popen([vtube] + args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        first_checkpoint(d, p)
        time.sleep(delay * length)
        p.send_signal(signal.SIGKILL)
        p.wait()
    if not os.path.exists(os.path.join(d, "run.json")):
        run(["resume", d, "-q"])
    check(same(d, ref, outputs), "%s: killed twice, resumed twice: outputs differ" % name)
    # Extend: 60 + 60 cycles equals 120.
    half = [o if o != "120" else "60" for o in opts]
    e = os.path.join(work, name + "_extend")
    run(["run", "-o", e, "-q"] + half)
    run(["analyze", e, "-q"])
    run(["extend", e, "--cycles", "60", "-q"])
    check(same(e, ref, outputs), "%s: 60 cycles extended by 60 differ from 120" % name)
    check(not os.path.exists(os.path.join(e, "analysis.json")), "%s: stale analysis.json kept" % name)
    info = open(os.path.join(e, "run.json")).read()
    check('"extended_from_cycles": [\n    60\n  ]' in info and '"cycles": 120' in info,
          "%s: run.json does not record the extension" % name)


# ---- refusals ----
def sections(path):
    """The vt_sections layout (docs/formats.md): magic, version, then named sections."""
    b = open(path, "rb").read()
    magic, ver, n = b[:8], struct.unpack_from("<I", b, 8)[0], struct.unpack_from("<I", b, 12)[0]
    pos, out = 16, []
    for _ in range(n):
        name = b[pos:pos + 16].rstrip(b"\0")
        length = struct.unpack_from("<Q", b, pos + 16)[0]
        out.append((name, b[pos + 28:pos + 28 + length]))
        pos += 28 + length
    return magic, ver, out


def write_sections(path, magic, ver, secs):
    b = magic + struct.pack("<II", ver, len(secs))
    for name, data in secs:
        b += name.ljust(16, b"\0") + struct.pack("<QI", len(data), zlib.crc32(data)) + data
    b += struct.pack("<I", zlib.crc32(b))
    open(path, "wb").write(b)


base = os.path.join(work, "base")
run(["run", "-o", base, "-q", "--H", "8", "--cycles", "30"])
ck = os.path.join(base, "checkpoint.vtc")
magic, ver, secs = sections(ck)
check(magic == b"VTUBECKP" and [s[0] for s in secs] == [b"vtube", b"params", b"engine", b"run"],
      "checkpoint layout: %r %r" % (magic, [s[0] for s in secs]))


def interrupted_copy(name, mutate):
    d = os.path.join(work, name)
    shutil.copytree(base, d)
    os.remove(os.path.join(d, "run.json"))
    mutate(os.path.join(d, "checkpoint.vtc"))
    before = {f: open(os.path.join(d, f), "rb").read() for f in os.listdir(d)}
    return d, before


def flip(path):
    b = bytearray(open(path, "rb").read())
    b[len(b) // 2] ^= 0x10
    open(path, "wb").write(bytes(b))


for name, mutate, needle in [
        ("corrupt", flip, "checksum"),
        ("truncated", lambda p: open(p, "r+b").truncate(os.path.getsize(p) - 9), "checksum"),
        ("other_vtube", lambda p: write_sections(p, magic, ver, [(b"vtube", b"0.0.9")] + secs[1:]),
         "written by vtube 0.0.9"),
        ("other_layout", lambda p: write_sections(p, magic, ver + 1, secs), "version"),
        ("other_run", lambda p: write_sections(p, magic, ver, secs[:2] + [
            (b"engine", secs[2][1][:8] + struct.pack("<d", 0.123) + secs[2][1][16:])] + secs[3:]),
         "another run")]:
    d, before = interrupted_copy(name, mutate)
    p = run(["resume", d], ok=(1,))
    check(needle in p.stderr, "%s checkpoint: the reason is not given: %s" % (name, p.stderr))
    after = {f: open(os.path.join(d, f), "rb").read() for f in os.listdir(d)}
    check(after == before, "%s checkpoint: files changed by a refused resume" % name)

p = run(["resume", base], ok=(1,))
check("complete" in p.stderr, "resume of a complete run: %s" % p.stderr)
d, _ = interrupted_copy("interrupted", lambda p: None)
p = run(["extend", d, "--cycles", "5"], ok=(1,))
check("vtube resume" in p.stderr, "extend of an interrupted run: %s" % p.stderr)
empty = os.path.join(work, "empty")
os.makedirs(empty)
p = run(["resume", empty], ok=(1,))
check("no checkpoint" in p.stderr, "resume of an empty directory: %s" % p.stderr)
p = run(["extend", base], ok=(2,))
check("--cycles" in p.stderr, "extend without --cycles: %s" % p.stderr)

print("test_resume:", "passed" if not fails else "FAILED (%d)" % len(fails))
sys.exit(1 if fails else 0)
