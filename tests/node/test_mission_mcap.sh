#!/usr/bin/env bash
# Flies a short mission and reads its mission.mcap with @mcap/core
# (check_mission_mcap.mjs: every channel, schemas, counts, one message of each
# decoded) and checks the recorder noted no failure of it.
#   test_mission_mcap.sh BIN_DIR SCENARIO NODE_DIR      exit 0 ok, 1 failed, 77 skipped
set -uo pipefail
BIN="$1"; SCENARIO="$2"; NODE_DIR="$3"
stamp="$(cat "$NODE_DIR/install.stamp" 2>/dev/null || echo "missing: $NODE_DIR/install.stamp (build mcq_node_packages)")"
if [ "$stamp" != "ok" ]; then
  echo "SKIP: the npm packages of the check are not installed: $stamp"; exit 77
fi
command -v node >/dev/null || { echo "SKIP: no node on PATH"; exit 77; }
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
if ! "$BIN/mcq_scenario" "$SCENARIO" --out "$tmp/run" --quiet --mcap > "$tmp/out.txt" 2>&1; then
  echo "FAIL: mcq_scenario $SCENARIO did not pass:"; tail -20 "$tmp/out.txt"; exit 1
fi
grep -h "mission.mcap" "$tmp/run/logs/"*.log 2>/dev/null | tail -2
node "$NODE_DIR/check_mission_mcap.mjs" "$tmp/run" || exit 1
if grep -q mcap_failed "$tmp/run/events.csv"; then echo "FAIL: events.csv notes an mcap failure"; exit 1; fi
echo "ok: mission.mcap reads in @mcap/core"
