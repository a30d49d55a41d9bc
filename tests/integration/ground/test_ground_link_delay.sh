#!/usr/bin/env bash
# A mission over a ground link with delay and loss (docs/ground-link.md): the
# ground's processes in a network namespace of their own behind a veth pair
# that delays and drops (netem, or the delay line where the kernel has no
# netem), UDP only. run_scenario_case flies the scenario (the verdict: landed,
# no link loss, no telemetry gap) and checks the record against the flight's
# own (every status and flight event, once and in order); this script checks
# that the link was real and was used:
#   - the start's ack and the map came a round trip (2 x delay) after asking;
#   - the flight's traffic to the ground crossed the veth (its packet counters)
#     and the emulator dropped packets;
#   - the ground's processes ran inside the namespace with UDP only;
#   - the namespace and the pair are gone afterwards.
#   test_ground_link_delay.sh BIN_DIR SCENARIO RUN_SCENARIO_CASE OUT_DIR
#   exit 0 ok, 1 failed, 77 skipped (not root, or no iproute2)
set -uo pipefail
BIN="$1"; SCENARIO="$2"; CASE="$3"; OUT="$4"
if [ "$(id -u)" -ne 0 ]; then echo "SKIP: needs root (the run makes a network namespace)"; exit 77; fi
tools_path="$PATH:/usr/sbin:/sbin"
if ! PATH="$tools_path" command -v ip >/dev/null; then echo "SKIP: no ip (Debian package iproute2)"; exit 77; fi
if ! PATH="$tools_path" command -v tc >/dev/null && ! PATH="$tools_path" command -v iptables >/dev/null; then
  echo "SKIP: neither tc (iproute2) nor iptables"; exit 77
fi
fail() { echo "FAIL: $*"; exit 1; }
delay="$(awk '$1 == "delay_s:" { print $2 }' "$SCENARIO")"
[ -n "$delay" ] || fail "$SCENARIO names no ground_link delay_s"
rtt="$(awk -v d="$delay" 'BEGIN { print 2 * d }')"

start_s=$SECONDS
"$CASE" "$BIN" "$SCENARIO" "$OUT"
rc=$?
echo "--- wall time of the run: $((SECONDS - start_s)) s"
echo "--- machine.txt:"; grep "^ground_link\|^dds_" "$OUT/machine.txt" 2>/dev/null
[ "$rc" -eq 0 ] || fail "run_scenario_case exited $rc (see $OUT)"

log="$OUT/logs/ground.log"
grep -q "^plan 'hil-link-delay' version 1 accepted" "$log" || fail "no accepted upload in $log"
# "command 'start' accepted (flight: ...); ack 10.01 s after sending"
ack="$(sed -n "s/^command 'start' accepted.*; ack \([0-9.]*\) s after sending$/\1/p" "$log" | tail -1)"
[ -n "$ack" ] || fail "no acknowledged start in $log"
# "map received: N bytes in K chunks, 10.01 s after the request -> FILE"
map_s="$(sed -n 's/^map received: .*, \([0-9.]*\) s after the request -> .*$/\1/p' "$log" | tail -1)"
[ -n "$map_s" ] || fail "no map received in $log"
echo "start acknowledged ${ack} s after sending, map ${map_s} s after the request (round trip ${rtt} s)"
awk -v a="$ack" -v m="$map_s" -v r="$rtt" 'BEGIN { exit !(a >= r && m >= r && a < r + 40 && m < r + 60) }' ||
  fail "the answers did not take a round trip of the link (start ${ack} s, map ${map_s} s, 2 x delay ${rtt} s)"
[ "$(stat -c %s "$OUT/map.bt" 2>/dev/null || echo 0)" -gt 1000 ] || fail "map.bt is missing or empty"

# What crossed the veth: every status the recorder has came across it.
rows=$(($(wc -l < "$OUT/telemetry.csv") - 1))
to_ground="$(sed -n 's/^ground_link_packets_to_ground: \([0-9]*\) .*/\1/p' "$OUT/machine.txt")"
to_vehicle="$(sed -n 's/^ground_link_packets_to_vehicle: \([0-9]*\) .*/\1/p' "$OUT/machine.txt")"
[ -n "$to_ground" ] && [ -n "$to_vehicle" ] || fail "machine.txt has no veth counters"
[ "$to_ground" -gt "$rows" ] || fail "$to_ground packets to the ground for $rows telemetry rows: the status did not cross the veth"
[ "$to_vehicle" -gt 0 ] || fail "no packet from the ground crossed the veth"
dropped="$(sed -n 's/^ground_link_delay_line: packets [0-9]*, dropped \([0-9]*\),.*/\1/p' "$OUT/machine.txt")"
if [ -z "$dropped" ]; then
  dropped="$(sed -n 's/^ground_link_netem_dropped: \([0-9]*\) to the ground, \([0-9]*\) to the vehicle/\1 \2/p' \
             "$OUT/machine.txt" | awk '{ print $1 + $2 }')"
fi
[ -n "$dropped" ] && [ "$dropped" -gt 0 ] || fail "the emulator dropped no packet (machine.txt)"
echo "veth: $to_ground packets to the ground, $to_vehicle to the vehicle, $dropped dropped; $rows telemetry rows"

# Where each process ran.
sum="$OUT/summary.txt"
for step in record upload start map; do
  line="$(grep "^command_$step: " "$sum")"
  case "$line" in
    *"MCQ_DDS_UDP_ONLY=1 "*"netns exec mcq-g\$DOMAIN "*) ;;
    *) fail "the $step ran outside the ground's namespace or not UDP only: $line" ;;
  esac
done
grep "^command_flight: " "$sum" | grep -q "netns" && fail "the flight ran in a namespace"
grep -q "^link_waits_given_up: 0$" "$OUT/flight/machine.txt" ||
  fail "the flight gave up waiting for the ground's heartbeat: $(grep link_wait "$OUT/flight/machine.txt")"

# Nothing left behind.
domain="$(sed -n 's/^dds_domain: //p' "$OUT/machine.txt")"
PATH="$tools_path" ip netns list | grep -q "^mcq-g$domain\b" && fail "namespace mcq-g$domain is still there"
[ -e "/sys/class/net/mcq-vr$domain" ] && fail "veth mcq-vr$domain is still there"
echo "ok: upload, start and map across ${delay} s of delay each way, the record complete, the link removed"
