# Sourced by the cluster tests: a single-node Slurm on loopback, all state under $VT_CL_DIR.
# slurm_start DIR: munged, slurmctld -D and slurmd -D as root, with a fresh munge key and a
# slurm.conf under DIR, on free loopback ports; exports SLURM_CONF. Returns 77 (with the reason
# on stderr) when Slurm cannot start here (1 instead with VT_REQUIRE_SLURM=1), 1 on other
# failures. slurm_stop (call it from a trap): cancels the instance's jobs, stops the three
# daemons by PID, then any slurmstepd of this instance that is left.

slurm_skip() {
    if [ "${VT_REQUIRE_SLURM:-0}" = 1 ]; then
        echo "FAIL (VT_REQUIRE_SLURM=1): $*" >&2
        return 1
    fi
    echo "SKIP: $*" >&2
    return 77
}

free_port() {
    python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}

# The slurmstepd processes of this instance (they carry its SLURM_CONF in their environment).
slurm_steps() {
    local e p
    for e in /proc/[0-9]*/environ; do
        p=${e#/proc/}
        p=${p%/environ}
        [ "$(cat "/proc/$p/comm" 2>/dev/null)" = slurmstepd ] || continue
        { tr '\0' '\n' <"$e"; } 2>/dev/null | grep -qxF "SLURM_CONF=$VT_CL_DIR/slurm.conf" && echo "$p"
    done
}

slurm_stop() {
    local p
    # Jobs of this instance first, so that none outlives the test.
    if [ -n "${VT_CL_DIR:-}" ] && [ -n "${VT_CL_PIDS:-}" ] && [ "${SLURM_CONF:-}" = "$VT_CL_DIR/slurm.conf" ]; then
        scancel --quiet --user="$(id -un)" 2>/dev/null || true
        for _ in $(seq 50); do
            [ -z "$(squeue -h 2>/dev/null)" ] && break
            sleep 0.1
        done
    fi
    for p in ${VT_CL_PIDS:-}; do
        kill "$p" 2>/dev/null || true
    done
    for p in ${VT_CL_PIDS:-}; do
        for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$p" 2>/dev/null || true
    done
    VT_CL_PIDS=
    if [ -n "${VT_CL_DIR:-}" ]; then
        for _ in $(seq 30); do
            [ -z "$(slurm_steps)" ] && break
            sleep 0.1
        done
        for p in $(slurm_steps); do kill -9 "$p" 2>/dev/null || true; done
    fi
}

slurm_start() {
    local d=$1
    VT_CL_DIR=$d
    VT_CL_PIDS=
    [ "$(id -u)" -eq 0 ] || { slurm_skip "the Slurm test runs the daemons as root (uid is $(id -u))"; return; }
    local b
    for b in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo python3; do
        command -v "$b" >/dev/null || { slurm_skip "$b is not installed (scripts/setup.sh installs munge, slurmctld, slurmd, slurm-client)"; return; }
    done
    mkdir -p "$d/munge" "$d/key" "$d/spool/ctld" "$d/spool/d" "$d/log" || return 1
    chmod 755 "$d" "$d/munge" && chmod 700 "$d/key" || return 1
    mungekey -c -k "$d/key/munge.key" >/dev/null 2>&1 ||
        dd if=/dev/urandom of="$d/key/munge.key" bs=1024 count=1 2>/dev/null || return 1
    chmod 400 "$d/key/munge.key"
    munged -F -f --key-file="$d/key/munge.key" --socket="$d/munge/munge.socket" \
        --pid-file="$d/key/munged.pid" --log-file="$d/log/munged.log" \
        --seed-file="$d/key/munged.seed" >"$d/log/munged.out" 2>&1 &
    VT_CL_PIDS="$!"
    local i
    for i in $(seq 50); do [ -S "$d/munge/munge.socket" ] && break; sleep 0.1; done
    [ -S "$d/munge/munge.socket" ] || { cat "$d/log/munged.out" "$d/log/munged.log" >&2 2>/dev/null; slurm_skip "munged did not start"; return; }

    local cport dport node cpus
    cport=$(free_port) && dport=$(free_port) || return 1
    node=vtnode
    cpus=$(nproc)
    cat >"$d/slurm.conf" <<CONF
ClusterName=vtube-test
SlurmctldHost=$(hostname -s)(127.0.0.1)
MailProg=/bin/true
SlurmctldPort=$cport
SlurmdPort=$dport
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$d/spool/ctld
SlurmdSpoolDir=$d/spool/d
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
SchedulerParameters=sched_min_interval=100000
KillWait=5
Waittime=0
NodeName=$node NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=vt Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF=$d/slurm.conf
    slurmctld -D -i -f "$d/slurm.conf" >"$d/log/slurmctld.out" 2>&1 &
    VT_CL_PIDS="$VT_CL_PIDS $!"
    slurmd -D -N "$node" -f "$d/slurm.conf" >"$d/log/slurmd.out" 2>&1 &
    VT_CL_PIDS="$VT_CL_PIDS $!"
    # Ready when the node is idle.
    local state=
    for i in $(seq 150); do
        state=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
        [ "$state" = idle ] && return 0
        for p in $VT_CL_PIDS; do kill -0 "$p" 2>/dev/null || break 2; done
        sleep 0.2
    done
    echo "slurm did not come up (node state '$state'); logs:" >&2
    tail -n 20 "$d"/log/*.log "$d"/log/*.out >&2 2>/dev/null
    slurm_skip "Slurm could not start on this machine"
}
