#!/usr/bin/env bash
# Flies a short mission with its live view (mcq_scenario --view PORT) and
# connects Foxglove's WebSocket client to it (check_live_view.mjs: every
# channel subscribed, one message of each decoded and checked); the mission
# must pass as it does without the view.
#   test_live_view.sh BIN_DIR SCENARIO NODE_DIR      exit 0 ok, 1 failed, 77 skipped
set -uo pipefail
BIN="$1"; SCENARIO="$2"; NODE_DIR="$3"
stamp="$(cat "$NODE_DIR/install.stamp" 2>/dev/null || echo "missing: $NODE_DIR/install.stamp (build mcq_node_packages)")"
if [ "$stamp" != "ok" ]; then
  echo "SKIP: the npm packages of the check are not installed: $stamp"; exit 77
fi
command -v node >/dev/null || { echo "SKIP: no node on PATH"; exit 77; }
tmp="$(mktemp -d)"
pid=""
cleanup() { [ -n "$pid" ] && kill "$pid" 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
# A port nobody listens on now (the kernel's choice).
port="$(node -e 'const s=require("net").createServer().listen(0,"127.0.0.1",()=>{console.log(s.address().port);s.close()})')"
"$BIN/mcq_scenario" "$SCENARIO" --out "$tmp/run" --quiet --view "$port" > "$tmp/out.txt" 2>&1 &
pid=$!
node "$NODE_DIR/check_live_view.mjs" "ws://127.0.0.1:$port" 300
check=$?
wait "$pid"; rc=$?; pid=""
echo "--- view log:"; cat "$tmp/run/logs/view.log" 2>/dev/null | tail -5
if [ "$check" -ne 0 ]; then
  echo "FAIL: the live view's check failed"; tail -20 "$tmp/out.txt"
  echo "--- Fast DDS warnings and errors of the run's processes:"
  for f in "$tmp"/run/logs/*.log; do
    sed 's/\x1b\[[0-9;]*m//g' "$f" | grep -E "(Warning|Error)\]" | sed "s|^|$(basename "$f"): |" | tail -15
  done
  exit 1
fi
if [ "$rc" -ne 0 ]; then echo "FAIL: mcq_scenario $SCENARIO with the view exited $rc:"; tail -20 "$tmp/out.txt"; exit 1; fi
grep -q "view: Foxglove WebSocket on ws://127.0.0.1:$port" "$tmp/run/logs/view.log" || { echo "FAIL: view.log does not name its URL"; exit 1; }
echo "ok: the live view serves every channel to Foxglove's client"
