"""vtube movie on a short synthetic run (analytic trajectories written by vt_synth_frames):
ffprobe says h264 / yuv420p / the expected frame count / duration = frames / fps; the index
(moov) precedes the data (faststart); decoded frame k matches the PNG render of frame k within a
compression tolerance, and clearly better than frame k + 3 does; the frame choice follows
fps and slow motion; an unwritable output exits 1 and leaves nothing behind.

usage: movie_test.py VTUBE SYNTH WORKDIR"""
import json
import os
import re
import shutil
import struct
import subprocess
import sys

vtube, synth, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
        print("FAIL", msg)


def run(*args):
    return subprocess.run(list(args), capture_output=True, text=True)


def probe(path):
    p = run("ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
            "stream=codec_name,pix_fmt,nb_read_frames,width,height,duration", "-of", "json", path)
    return json.loads(p.stdout)["streams"][0]


def top_atoms(path):
    data = open(path, "rb").read()
    atoms, off = [], 0
    while off + 8 <= len(data):
        size, kind = struct.unpack_from(">I4s", data, off)
        if size == 1:
            size = struct.unpack_from(">Q", data, off + 8)[0]
        atoms.append(kind.decode("latin1"))
        if size < 8:
            break
        off += size
    return atoms


vtf = os.path.join(work, "syn.vtf")
FPC, CYCLES = 24, 2
subprocess.run([synth, vtf, "12", str(CYCLES), str(FPC)], check=True)
n_rec = CYCLES * FPC + 1  # 49 recorded frames, t = k / (f FPC), f = 10 Hz

# 1. fps 24 and slow motion 10: one recorded frame per movie frame (step f FPC / (fps S) = 1)
mp4 = os.path.join(work, "m.mp4")
p = run(vtube, "movie", vtf, "-o", mp4, "--size", "640x360", "--fps", "24", "--slowmo", "10")
check(p.returncode == 0, "movie exit %d: %s" % (p.returncode, p.stderr))
s = probe(mp4)
check(s["codec_name"] == "h264", "codec %s" % s["codec_name"])
check(s["pix_fmt"] == "yuv420p", "pix_fmt %s" % s["pix_fmt"])
check((s["width"], s["height"]) == (640, 360), "size %sx%s" % (s["width"], s["height"]))
check(int(s["nb_read_frames"]) == n_rec, "frames %s, expected %d" % (s["nb_read_frames"], n_rec))
check(abs(float(s["duration"]) - n_rec / 24.0) < 1e-3,
      "duration %s, expected %.4f" % (s["duration"], n_rec / 24.0))
atoms = top_atoms(mp4)
check("moov" in atoms and "mdat" in atoms and atoms.index("moov") < atoms.index("mdat"),
      "faststart: atoms %s" % atoms)
check(not [f for f in os.listdir(work) if "partial" in f], "temporary file left")

# 2. decoded frame k against the PNG render of frame k
png = os.path.join(work, "png")
p = run(vtube, "render", vtf, "-o", png, "--size", "640x360")
check(p.returncode == 0, "render exit %d: %s" % (p.returncode, p.stderr))


def psnr(a, b):
    p = run(vtube, "imgdiff", a, b)
    m = re.search(r"PSNR ([0-9.]+) dB", p.stdout)
    check(m is not None, "imgdiff output: %s %s" % (p.stdout, p.stderr))
    return float(m.group(1)) if m else 0.0


for k in (0, 20, n_rec - 1):  # the first, a middle and the last frame (the last must be there)
    dec = os.path.join(work, "dec%d.png" % k)
    p = run("ffmpeg", "-v", "error", "-i", mp4, "-vf", "select=eq(n\\,%d)" % k, "-vframes", "1",
            "-pix_fmt", "rgb24", "-y", dec)
    check(p.returncode == 0 and os.path.exists(dec), "decode frame %d: %s" % (k, p.stderr))
    same = psnr(dec, os.path.join(png, "frame_%06d.png" % k))
    other = psnr(dec, os.path.join(png, "frame_%06d.png" % ((k + 3) % n_rec)))
    # crf 20 on flat graphics: well above 30 dB; a neighbouring frame is far worse
    check(same > 30, "frame %d: PSNR %.1f dB against its PNG" % (k, same))
    check(same > other + 3, "frame %d: PSNR %.1f (same) vs %.1f (k+3)" % (k, same, other))

# 3. default slow motion with a recording coarser than fps: every recorded frame once
mp4b = os.path.join(work, "b.mp4")
p = run(vtube, "movie", vtf, "-o", mp4b, "--size", "640x360", "--fps", "30")
check(p.returncode == 0, "default slowmo exit %d" % p.returncode)
check("fewer than --fps 30" in p.stderr, "no note about the coarse recording: %s" % p.stderr)
check(int(probe(mp4b)["nb_read_frames"]) == n_rec, "default slowmo frame count")

# 4. a slow motion the recording cannot supply: S = 20 needs 2 movie frames per recorded one
mp4c = os.path.join(work, "c.mp4")
p = run(vtube, "movie", vtf, "-o", mp4c, "--size", "640x360", "--fps", "24", "--slowmo", "20",
        "--cycles", "0:1")
expect = 2 * FPC + 1  # cycles 0..1 hold FPC + 1 recorded frames, each shown twice but the last
check(p.returncode == 0, "slowmo 20 exit %d" % p.returncode)
check("repeat" in p.stderr, "no warning about repeated frames: %s" % p.stderr)
check(int(probe(mp4c)["nb_read_frames"]) == expect,
      "slowmo 20: %s frames, expected %d" % (probe(mp4c)["nb_read_frames"], expect))

# 5. unwritable outputs: exit 1, nothing left behind
for bad in ("/nonexistent-dir/x.mp4", work):  # a missing directory; a path that is a directory
    before = sorted(os.listdir(work))
    p = run(vtube, "movie", vtf, "-o", bad, "--size", "640x360")
    check(p.returncode == 1 and "error" in p.stderr, "output %s: exit %d %s" % (bad, p.returncode,
                                                                                p.stderr))
    check(sorted(os.listdir(work)) == before, "output %s left files behind" % bad)

# 6. bad usage
for args in (["--size", "641x360"], ["--fps", "0"], ["--crf", "60"], ["--preset", "quick"],
             ["--slowmo", "x"]):
    p = run(vtube, "movie", vtf, "-o", os.path.join(work, "u.mp4"), *args)
    check(p.returncode == 2, "%s: exit %d" % (args, p.returncode))

if failures:
    sys.exit(1)
print("movie: all checks passed")
