#!/usr/bin/env bash
# Every mcq program keeps the tools' conventions (README, "Exit codes"):
# --version names the program, the project's version and the source commit it
# was built from; --help exits 0; a usage error exits 2; bad input (a missing
# or invalid file) exits 2 with a message naming the file; a check that fails
# exits 1.
#   test_tool_conventions.sh SOURCE_DIR BIN_DIR
set -uo pipefail
SRC="$1"; BIN="$2"
fail=0
check() { if [ "$1" != "$2" ]; then echo "FAIL: $3 (got $1, want $2)"; fail=1; else echo "ok: $3"; fi; }
has() { case "$1" in *"$2"*) echo "ok: $3";; *) echo "FAIL: $3: '$2' not in: $1"; fail=1;; esac; }

version="$(sed -n 's/^project(mcq VERSION \([0-9.]*\).*/\1/p' "$SRC/CMakeLists.txt")"
commit="unknown"
if git -C "$SRC" rev-parse HEAD >/dev/null 2>&1; then commit="$(git -C "$SRC" rev-parse --short=12 HEAD)"; fi

for p in mcq_flight mcq_sim mcq_ground mcq_scenario mcq_campaign mcq_world_tool mcq_topology_table mcq_link_delay; do
  out="$("$BIN/$p" --version 2>&1)"; check $? 0 "$p --version exits 0"
  case "$out" in
    "$p $version (commit $commit)"|"$p $version (commit $commit-dirty)") echo "ok: $p --version: $out" ;;
    *) echo "FAIL: $p --version printed '$out', want '$p $version (commit $commit[-dirty])'"; fail=1 ;;
  esac
  "$BIN/$p" --help >/dev/null 2>&1; check $? 0 "$p --help exits 0"
  "$BIN/$p" --no-such-option >/dev/null 2>&1; check $? 2 "$p with an unknown option exits 2"
done
"$BIN/mcq_ground" no-such-command >/dev/null 2>&1; check $? 2 "mcq_ground with an unknown subcommand exits 2"
out="$("$SRC/mcq" --version)"; check $? 0 "./mcq --version exits 0"
case "$out" in "mcq $version (commit $commit"*) echo "ok: ./mcq --version: $out" ;; *) echo "FAIL: ./mcq --version: $out"; fail=1 ;; esac

tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
printf 'plan_id: [unclosed\n' > "$tmp/broken.yaml"
printf 'plan_id: x\nversion: 1\nmission_time_budget_s: -5\n' > "$tmp/invalid-plan.yaml"
printf 'no_such_key: 1\n' > "$tmp/bad-tuning.yaml"

out="$("$BIN/mcq_ground" validate "$tmp/invalid-plan.yaml" 2>&1)"; check $? 1 "validate of an invalid plan exits 1 (the check failed)"
has "$out" "invalid-plan.yaml" "validate names the file"
out="$("$BIN/mcq_ground" validate "$tmp/missing.yaml" 2>&1)"; check $? 2 "validate of a missing file exits 2"
out="$("$BIN/mcq_ground" --domain 0 upload "$tmp/invalid-plan.yaml" --timeout 1 2>&1)"; check $? 2 "upload of an invalid plan exits 2 (bad input), before any DDS"
has "$out" "invalid-plan.yaml" "upload names the file"
out="$("$BIN/mcq_scenario" "$tmp/broken.yaml" --out "$tmp/run" 2>&1)"; check $? 2 "mcq_scenario with a broken scenario file exits 2"
has "$out" "broken.yaml" "mcq_scenario names the scenario file"
out="$("$BIN/mcq_scenario" "$SRC/ground/scenarios/default.yaml" --strategy no_such --out "$tmp/run2" 2>&1)"; check $? 2 "mcq_scenario --strategy with an unknown name exits 2"
has "$out" "--strategy" "mcq_scenario names the option"
out="$("$BIN/mcq_campaign" "$tmp/broken.yaml" --out "$tmp/camp" 2>&1)"; check $? 2 "mcq_campaign with a broken campaign file exits 2"
out="$("$BIN/mcq_sim" --world "$tmp/broken.yaml" 2>&1)"; check $? 2 "mcq_sim with a broken world file exits 2"
has "$out" "broken.yaml" "mcq_sim names the world file"
out="$("$BIN/mcq_flight" --config "$tmp/bad-tuning.yaml" --print-tuning 2>&1)"; check $? 2 "mcq_flight with a bad tuning file exits 2"
has "$out" "no_such_key" "mcq_flight names the bad key"
out="$("$BIN/mcq_world_tool" "$tmp/broken.yaml" 2>&1)"; check $? 2 "mcq_world_tool with a broken world file exits 2"
exit $fail
