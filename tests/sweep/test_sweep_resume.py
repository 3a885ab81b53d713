#!/usr/bin/python3
"""Sweeps and cluster tasks resume an interrupted run from its checkpoint instead of from zero:
a sweep killed with SIGKILL mid-run, run again, leaves the same summaries and the same series
bytes as a sweep never interrupted, and at least one run reports it was resumed; the same for a
task (`--task I`) killed and run again.

usage: test_sweep_resume.py VTUBE WORKDIR"""
import glob, json, os, shutil, signal, subprocess, sys, time

vtube, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
fails = []


def check(cond, msg):
    if not cond:
        fails.append(msg)
        print("FAIL", msg)


grid = ["--H", "26,28", "--cycles", "150"]
ref = os.path.join(work, "ref")
subprocess.run([vtube, "sweep", "-o", ref, "-q", "-j", "2"] + grid, check=True)


def wait_for_checkpoints(pattern, timeout=60):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if glob.glob(pattern):
            return True
        time.sleep(0.02)
    return False


# ---- a local sweep, killed ----
sw = os.path.join(work, "sw")
p = subprocess.Popen([vtube, "sweep", "-o", sw, "-q", "-j", "2"] + grid,
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
# The sweep's runs checkpoint after settling and every 50 cycles: kill soon after the first one,
# well before a run can end (150 cycles take ~0.5 s here), however fast the machine.
ok = wait_for_checkpoints(os.path.join(sw, "runs", ".tmp-*", "checkpoint.vtc"))
time.sleep(0.1)
p.send_signal(signal.SIGKILL)
p.wait()
left = glob.glob(os.path.join(sw, "runs", ".tmp-*", "checkpoint.vtc"))
check(ok and left, "no interrupted run with a checkpoint was left to resume")
subprocess.run([vtube, "sweep", "-o", sw, "-q", "-j", "2"] + grid, check=True)
for f in ("summary.csv", "summary_points.csv"):
    check(open(os.path.join(sw, f), "rb").read() == open(os.path.join(ref, f), "rb").read(),
          "local sweep: %s differs from an uninterrupted sweep" % f)
resumed = 0
for d in glob.glob(os.path.join(ref, "runs", "H*")):
    rid = os.path.basename(d)
    mine = os.path.join(sw, "runs", rid)
    check(open(os.path.join(mine, "series.csv"), "rb").read() ==
          open(os.path.join(d, "series.csv"), "rb").read(), "local sweep: %s series differ" % rid)
    resumed += json.load(open(os.path.join(mine, "run.json")))["resumed"]
check(resumed >= 1, "local sweep: no run was resumed from its checkpoint")
check(not glob.glob(os.path.join(sw, "runs", ".tmp-*")), "local sweep: leftovers remain")

# ---- a cluster task, killed ----
tl = os.path.join(work, "tasks.txt")
subprocess.run([vtube, "sweep", "--emit-tasks", tl, "-q"] + grid, check=True)
cl = os.path.join(work, "cl")
p = subprocess.Popen([vtube, "sweep", "--task", "2", "--tasks", tl, "-o", cl, "-q"],
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
ok = wait_for_checkpoints(os.path.join(cl, "runs", ".task-*", "checkpoint.vtc"))
time.sleep(0.1)
p.send_signal(signal.SIGKILL)
p.wait()
check(ok and glob.glob(os.path.join(cl, "runs", ".task-*", "checkpoint.vtc")),
      "task: no checkpoint left by the killed attempt")
for i in ("1", "2"):
    subprocess.run([vtube, "sweep", "--task", i, "--tasks", tl, "-o", cl, "-q"], check=True)
c = subprocess.run([vtube, "sweep", "--collect", cl, "--tasks", tl, "-q"])
check(c.returncode == 0, "task: collect after the resumed task says something is missing")
check(open(os.path.join(cl, "summary.csv"), "rb").read() ==
      open(os.path.join(ref, "summary.csv"), "rb").read(), "task: summary.csv differs")
rid = open(tl).read().splitlines()[1].split()[0]
info = json.load(open(os.path.join(cl, "runs", rid, "run.json")))
check(info["resumed"] == 1, "task: the killed task was not resumed (resumed = %s)" % info["resumed"])

print("test_sweep_resume:", "passed" if not fails else "FAILED (%d)" % len(fails))
sys.exit(1 if fails else 0)
