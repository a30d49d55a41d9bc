#!/usr/bin/env bash
# The ./mcq entry point's conventions: --help exits 0, an unknown command exits 2,
# and set-up without root or sudo names the missing packages and the way to skip it.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
fail=0
check() { if [ "$1" != "$2" ]; then echo "FAIL: $3 (got $1, want $2)"; fail=1; else echo "ok: $3"; fi; }

"$ROOT/mcq" --help >/dev/null 2>&1; check $? 0 "./mcq --help exits 0"
"$ROOT/mcq" >/dev/null 2>&1; check $? 0 "./mcq without a command prints usage, exits 0"
"$ROOT/mcq" no-such-command >/dev/null 2>&1; check $? 2 "unknown command exits 2"

# A copy of the script with a package list naming a package that cannot be installed,
# run as an unprivileged user whose PATH has no sudo.
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/cmake"; cp "$ROOT/mcq" "$tmp/mcq"
echo "mcq-no-such-package-for-test" > "$tmp/cmake/debian-packages.txt"
chmod -R a+rX "$tmp"
if [ "$(id -u)" -eq 0 ] && id nobody >/dev/null 2>&1; then
  out="$(cd "$tmp" && setpriv --reuid=nobody --regid=nogroup --clear-groups env -i PATH=/usr/bin:/bin HOME=/nonexistent bash ./mcq setup 2>&1)"
  rc=$?
  if command -v sudo >/dev/null 2>&1; then
    echo "skip: sudo is installed here, the no-sudo message cannot be shown"
  else
    check "$rc" 2 "setup without root or sudo exits 2"
    case "$out" in *"mcq-no-such-package-for-test"*) echo "ok: names the missing package";; *) echo "FAIL: missing package not named: $out"; fail=1;; esac
    case "$out" in *"MCQ_NO_SETUP=1"*) echo "ok: says how to skip";; *) echo "FAIL: MCQ_NO_SETUP not mentioned: $out"; fail=1;; esac
  fi
fi
out="$(cd "$tmp" && MCQ_NO_SETUP=1 bash ./mcq setup 2>&1)"; check $? 0 "MCQ_NO_SETUP=1 skips set-up"
exit $fail
