#!/usr/bin/env bash
# Every file of a lockstep run is the same for a seed, except what is of the
# machine: machine.txt (the run's, the flight's, the simulator's: wall and CPU times, DDS
# domain, host), the process logs (logs/), the run's fresh key folder (keys/) and mission.mcap if asked for (its log
# times are the recorder's wall-clock receive times). The flight's checkpoint
# (flight/checkpoint/checkpoint.txt) is compared without its command-gate
# lines and checksum: the gate keeps the ground's last command sequence
# number, which the ground takes from its wall clock. The scenario is flown twice
# into the same folder (the first run moved aside), and every other file is
# compared byte for byte.
#   test_run_determinism.sh BIN_DIR SCENARIO
set -uo pipefail
BIN="$1"; SCENARIO="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fly() {
  if ! "$BIN/mcq_scenario" "$SCENARIO" --out "$tmp/run" --quiet > "$tmp/out.txt" 2>&1; then
    echo "FAIL: mcq_scenario $SCENARIO did not pass:"; tail -20 "$tmp/out.txt"; exit 1
  fi
}
fly; mv "$tmp/run" "$tmp/first"
fly
fail=0; compared=0
while IFS= read -r f; do
  case "$f" in */machine.txt|./logs/*|./mission.mcap|./keys/*) continue ;; esac
  compared=$((compared + 1))
  if [ ! -f "$tmp/run/$f" ]; then echo "FAIL: $f only in the first run"; fail=1; continue; fi
  if [ "$f" = ./flight/checkpoint/checkpoint.txt ]; then
    masked() { grep -v -e '^gate\.issuer\.' -e '^checksum ' "$1"; }
    if ! diff <(masked "$tmp/first/$f") <(masked "$tmp/run/$f") > /dev/null; then
      echo "FAIL: $f differs (gate lines and checksum aside):"; diff <(masked "$tmp/first/$f") <(masked "$tmp/run/$f") | head -10; fail=1
    fi
    continue
  fi
  if ! cmp -s "$tmp/first/$f" "$tmp/run/$f"; then
    echo "FAIL: $f differs:"; diff "$tmp/first/$f" "$tmp/run/$f" | head -10; fail=1
  fi
done < <(cd "$tmp/first" && find . -type f | sort)
extra="$(cd "$tmp/run" && find . -type f | sort | while read -r f; do [ -f "$tmp/first/$f" ] || echo "$f"; done)"
[ -z "$extra" ] || { echo "FAIL: only in the second run: $extra"; fail=1; }
for f in machine.txt flight/machine.txt sim/machine.txt; do
  [ -s "$tmp/run/$f" ] || { echo "FAIL: no $f"; fail=1; }
done
echo "compared $compared files"
[ "$compared" -ge 20 ] || { echo "FAIL: too few files compared"; fail=1; }
[ $fail -eq 0 ] && echo "ok: every file but machine.txt, logs/ and mission.mcap is the same"
exit $fail
