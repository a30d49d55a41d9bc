#!/usr/bin/env bash
# The soak's smoke: two of its missions back to back with mcq_campaign --soak;
# every run must be found clean (passed, no process failed or crashed, no
# telemetry row lost), and soak.txt must say so run by run.
#   test_soak_smoke.sh BIN_DIR CAMPAIGN      exit 0 ok, 1 failed
set -uo pipefail
BIN="$1"; CAMPAIGN="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$BIN/mcq_campaign" "$CAMPAIGN" --out "$tmp/soak" --soak --quiet > "$tmp/out.txt" 2>&1
rc=$?
cat "$tmp/soak/soak.txt" 2>/dev/null || { echo "FAIL: no soak.txt"; tail -30 "$tmp/out.txt"; exit 1; }
[ "$rc" -eq 0 ] || { echo "FAIL: mcq_campaign --soak exited $rc"; tail -30 "$tmp/out.txt"; exit 1; }
for label in nominal-straight ground-link-outage; do
  grep -qx "soak: $label: clean" "$tmp/soak/soak.txt" || { echo "FAIL: $label not clean"; exit 1; }
done
grep -qx "soak: 2 of 2 runs clean" "$tmp/soak/soak.txt" || { echo "FAIL: the total line"; exit 1; }
echo "ok: both runs clean"
