#!/usr/bin/env bash
# slurm_compare.sh ADVROAD SCENARIO WORK
# A one-node Slurm cluster on this machine (munged, slurmctld and slurmd on localhost,
# configured in WORK, on free ports), a 4-task job array of a 4-run advroad compare
# submitted with tools/slurm/compare.sbatch (its dependent merge job included), and
# the merged folder checked against the same compare run here (same_outputs.py).
#
# Exit 77 (ctest: skipped) only where Slurm cannot start here, saying why: not root
# (Debian's Slurm runs its daemons as root here: SlurmUser=root), slurm-wlm or munge
# not installed (tools/setup installs them), or a daemon that does not come up. Once
# the node is up, anything wrong is a failure. The daemons are stopped on every exit.
set -u
advroad=$1 scenario=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
variants=dd-adaptive@2,none@2,zero-velocity@2,dd-fixed@2
skip() { echo "SKIP: $* (Slurm cannot start here; the test needs it)"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }

[[ $(id -u) == 0 ]] || skip "not root: this test runs slurmctld and slurmd as root"
for program in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$program" >/dev/null || skip "$program not found (Debian: apt-get install slurm-wlm munge, in tools/setup)"
done
id munge >/dev/null 2>&1 || skip "no user munge (the munge package makes it)"

rm -rf "$work" && mkdir -p "$work" && chmod 755 "$work" || fail "cannot make $work"
mkdir -p "$work"/{munge,munge-socket,state,spool,log,run}
# munged wants its key private and its socket's folder open to all.
chown munge:munge "$work/munge" "$work/munge-socket" && chmod 700 "$work/munge" && chmod 755 "$work/munge-socket"

pids=()
cleanup() {
  if [[ -n ${SLURM_CONF:-} ]]; then
    scancel --quiet --user=root --partition=advroad-test 2>/dev/null
    sleep 1
  fi
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# munged, as the munge user, on its own socket and key.
mungekey --create --keyfile="$work/munge/munge.key" >"$work/log/mungekey.log" 2>&1 || skip "mungekey failed: $(cat "$work/log/mungekey.log")"
chown munge:munge "$work/munge/munge.key" && chmod 400 "$work/munge/munge.key"
socket=$work/munge-socket/munge.socket
setpriv --reuid=munge --regid=munge --init-groups munged --foreground --key-file="$work/munge/munge.key" --socket="$socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" \
  >"$work/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -S $socket ]] && break; sleep 0.1; done
[[ -S $socket ]] || skip "munged did not start: $(tail -3 "$work/log/munged.out" "$work/munge/munged.log" 2>/dev/null)"

# Two free TCP ports for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
export SLURM_CONF=$work/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=advroad-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool/slurmd-%n
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
SlurmdTimeout=60
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=advroad-test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -D -c -f "$SLURM_CONF" >"$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/log/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %T 2>/dev/null | head -1)
  [[ $state == idle ]] && break
  sleep 0.5
done
if [[ $state != idle ]]; then
  skip "the node did not come up (state '${state:-none}'): slurmctld: $(tail -2 "$work/log/slurmctld.log" "$work/log/slurmctld.out" 2>/dev/null | tr '\n' ' ') slurmd: $(tail -2 "$work/log/slurmd.log" "$work/log/slurmd.out" 2>/dev/null | tr '\n' ' ')"
fi
echo "Slurm $(sinfo -V) up: node $host, $(nproc) CPUs, ports $ctld_port/$slurmd_port"

# The array and its merge, as a user submits them.
cd "$work" || fail "cd $work"
submitted=$(SCENARIOS=$scenario OUT=$work/out TASKS=4 VARIANTS=$variants ADVROAD=$advroad "$root/tools/slurm/compare.sbatch" 2>&1) ||
  fail "compare.sbatch did not submit: $submitted"
echo "$submitted"
array=$(sed -n 's/.*array job \([0-9]*\).*/\1/p' <<<"$submitted")
merge=$(sed -n 's/.*merge job \([0-9]*\).*/\1/p' <<<"$submitted")
[[ -n $array && -n $merge ]] || fail "no job ids in: $submitted"

# The same compare here, meanwhile (only its wall-clock figures differ).
"$advroad" compare "$scenario" --variants "$variants" --jobs 2 --out "$work/single" >"$work/log/single.log" 2>&1 ||
  fail "the single-machine compare exited $?: $(tail -3 "$work/log/single.log")"

for ((t = 0; t < 240; t++)); do
  [[ -z $(squeue -h -j "$array,$merge" 2>/dev/null) ]] && break
  sleep 0.5
done
states=$(scontrol -o show job "$array" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr -s ' \n' ' ')
merge_state=$(scontrol -o show job "$merge" | grep -o 'JobState=[A-Z_]*')
echo "array: $states; merge: $merge_state"
[[ -z $(squeue -h -j "$array,$merge" 2>/dev/null) ]] || fail "the jobs did not finish in 120 s: $(squeue -j "$array,$merge")"
[[ $states == " 4 JobState=COMPLETED " ]] ||
  fail "array tasks did not all complete ($states): $(tail -n 3 "$work"/out/logs/advroad-compare-*.out 2>/dev/null)"
[[ $merge_state == JobState=COMPLETED ]] || fail "merge job $merge_state: $(tail -n 5 "$work"/out/logs/advroad-merge-*.out 2>/dev/null)"
for i in 0 1 2 3; do
  [[ -s $work/out/shards/shard-$i-of-4/shard.json ]] || fail "array task $i wrote no shard-$i-of-4/shard.json"
done
python3 "$here/same_outputs.py" "$work/single" "$work/out/merged"
