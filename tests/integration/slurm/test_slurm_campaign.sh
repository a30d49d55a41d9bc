#!/usr/bin/env bash
# mcq_campaign --slurm against a real single-node Slurm started here on
# localhost (munged, slurmctld, slurmd from Debian's munge and slurm-wlm, as
# root, on private sockets, ports and state folders): a two-run matrix
# campaign is submitted as a job array and a compare job, and the test checks
# what the jobs left: both runs flown and passed, host-only DDS, the
# per-configuration statistics. docs/campaigns.md.
#   test_slurm_campaign.sh BIN_DIR SCENARIO      exit 0 ok, 1 failed, 77 skipped
set -uo pipefail
BIN="$1"; SCENARIO="$2"
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" = 0 ] || skip "starting slurmctld, slurmd and munged needs root"
for exe in munged munge slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$exe" >/dev/null || skip "$exe not installed (Debian packages munge, slurm-wlm)"
done

tmp="$(mktemp -d /tmp/mcq_slurm.XXXXXX)"
chmod 755 "$tmp"
cleanup() {
  [ -n "${SLURM_CONF:-}" ] && scontrol shutdown >/dev/null 2>&1
  for pid in "$tmp"/slurmd.pid "$tmp"/slurmctld.pid; do [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null; done
  [ -S "$tmp/munge/socket" ] && munged --stop --socket="$tmp/munge/socket" >/dev/null 2>&1
  rm -rf "$tmp"
}
trap cleanup EXIT

# munge: a key of this test's own, its own socket.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" && chmod 711 "$tmp/munge"
head -c 1024 /dev/urandom > "$tmp/munge/munge.key" && chmod 400 "$tmp/munge/munge.key"
munged --force --socket="$tmp/munge/socket" --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/pid" \
  --log-file="$tmp/munge/log" --seed-file="$tmp/munge/seed" || skip "munged would not start: $(tail -1 "$tmp/munge/log")"

# Two free TCP ports of this host for slurmctld and slurmd.
read -r ctld_port d_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node="$(hostname -s)"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=mcqtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=mcq Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -f "$SLURM_CONF" || skip "slurmctld would not start: $(tail -3 "$tmp/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" -N "$node" || skip "slurmd would not start: $(tail -3 "$tmp/slurmd.log" 2>/dev/null)"
# The node registers with the controller: wait for it to be schedulable (60 s at most).
state=""
for _ in $(seq 600); do
  state="$(sinfo -h -n "$node" -o %T 2>/dev/null)"
  case "$state" in idle*|mixed*|allocated*) break ;; esac
  sleep 0.1
done
case "$state" in idle*|mixed*|allocated*) ;; *) skip "the Slurm node never became idle (state '$state'): $(tail -3 "$tmp/slurmd.log")" ;; esac
echo "Slurm up: node $node, ports $ctld_port/$d_port"

# Two seeds of the short straight-tube mission: one configuration, two runs.
cat > "$tmp/campaign.yaml" <<YAML
campaign: slurm-test
description: two seeds of the short straight-tube mission on Slurm
matrix:
  scenario: $SCENARIO
  seeds: [3, 4]
YAML
out="$tmp/out"
"$BIN/mcq_campaign" "$tmp/campaign.yaml" --out "$out" --slurm --slurm-wait --slurm-cpus 1 --wall-limit 600 \
  > "$tmp/submit.txt" 2>&1
rc=$?
cat "$tmp/submit.txt"
for f in "$out"/slurm/*.log; do echo "--- $f"; tail -5 "$f"; done
[ "$rc" = 0 ] || fail "mcq_campaign --slurm --slurm-wait exited $rc"
grep -q "^array_job: [0-9]" "$tmp/submit.txt" || fail "no array job id printed"
grep -q "^compare_job: [0-9]" "$tmp/submit.txt" || fail "no compare job id printed"
for label in s3 s4; do
  s="$out/$label/summary.txt"
  [ -f "$s" ] || fail "run $label left no summary.txt (its task's log: $out/slurm/run-*.log)"
  grep -q "^verdict: PASS" "$s" || fail "run $label: $(grep '^verdict' "$s")"
  grep -q "^dds_transports: UDPv4 on loopback only (MCQ_DDS_HOST_ONLY=1)" "$out/$label/machine.txt" ||
    fail "run $label did not fly host-only: $(grep dds_transports "$out/$label/machine.txt")"
done
[ -f "$out/slurm/run-0.log" ] && [ -f "$out/slurm/run-1.log" ] || fail "one log per array task expected"
grep -q "^run s3: kept, exit 0, outcome landed, verdict PASS" "$out/campaign.txt" || fail "campaign.txt: $(cat "$out/campaign.txt")"
python3 - "$out" <<'PY' || exit 1
import csv, json, sys
out = sys.argv[1]
j = json.load(open(f"{out}/campaign.json"))
assert [r["label"] for r in j["runs"]] == ["s3", "s4"], j["runs"]
assert [r["seed"] for r in j["runs"]] == [3, 4]
conf = j["configurations"]
assert len(conf) == 1 and conf[0]["configuration"] == "run" and conf[0]["runs"] == ["s3", "s4"], conf
vol = conf[0]["figures"]["explored_final_m3"]
v = [r["figures"]["explored_final_m3"] for r in j["runs"]]
assert vol["n"] == 2 and abs(vol["mean"] - sum(v) / 2) < 1e-6 * max(1.0, vol["mean"]), (vol, v)
assert vol["min"] == min(v) and vol["max"] == max(v), (vol, v)
rows = list(csv.DictReader(open(f"{out}/comparison/configurations.csv")))
assert len(rows) == 1 and rows[0]["runs"] == "2", rows
html = open(f"{out}/comparison/comparison.html").read()
assert "id='configurations'" in html, "the comparison page has no per-configuration table"
print("ok: campaign.json and the comparison page carry the configuration's statistics", vol)
PY
echo "ok: a two-run campaign flew as a Slurm job array and was compared by the dependent job"
