#!/usr/bin/env bash
# The report's 3-D view in a real browser (headless Chromium from Debian):
# a run folder made here (a helix through a tube of map points, phases,
# goals, two re-positions, one fault event) gets its report.html, which must
# load without a script error, draw a canvas that is not blank, and count
# what it drew; a broken three.js must be reported by the page, not hidden;
# without three.js the report says why it has no 3-D view.
#   test_report_3d.sh PYTHON REPORT_SCRIPT WEB_DIR      exit 0 ok, 1 failed, 77 skipped
set -uo pipefail
PY="$1"; SCRIPT="$2"; WEB="$3"
fail() { echo "FAIL: $*"; exit 1; }
stamp="$(cat "$WEB/../install.stamp" 2>/dev/null || echo "missing: $WEB/../install.stamp (build mcq_web_packages)")"
[ "$stamp" = ok ] || { echo "SKIP: three.js is not installed: $stamp"; exit 77; }
CHROMIUM="$(command -v chromium || command -v chromium-browser || true)"
[ -n "$CHROMIUM" ] || { echo "SKIP: no chromium (Debian package chromium)"; exit 77; }
"$PY" -c "import matplotlib" 2>/dev/null || { echo "SKIP: $PY has no matplotlib"; exit 77; }
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
run="$tmp/run"; mkdir -p "$run"

"$PY" - "$run" <<'PY'
import math, sys
run = sys.argv[1]
with open(f"{run}/telemetry.csv", "w") as f:
    f.write("t_s,phase,x_m,y_m,z_m,yaw_rad,forward_speed_m_s,explored_volume_m3,distance_from_base_m,"
            "goal_x_m,goal_y_m,goal_z_m\n")
    for i in range(600):
        t = 0.1 * i
        ph = "takeoff" if t < 5 else "explore" if t < 40 else "reposition" if t < 50 else "homing"
        x, y, z = 0.3 * t, 1.5 * math.cos(t / 3), 1.5 + 0.5 * math.sin(t / 3)
        gx = 2.0 * (1 + int(t // 10))
        f.write(f"{t:.1f},{ph},{x:.3f},{y:.3f},{z:.3f},0,0.3,{10 * t:.1f},{x:.3f},{gx},0,1.5\n")
with open(f"{run}/events.csv", "w") as f:
    f.write("t_s,source,severity,code,text\n")
    f.write('40.0,flight,info,reposition,"global re-position to (9.5, 1.0, 1.6): no directly accessible frontier"\n')
    f.write("45.0,flight,info,reposition,re-position without a point\n")
    f.write("30.0,sim,warn,fault_start,lidar dropout\n")
with open(f"{run}/map.xyz", "w") as f:
    for i in range(200):
        for k in range(36):
            a = k * math.pi / 18
            f.write(f"{0.1 * i:.2f} {3 * math.cos(a):.3f} {1.5 + 3 * math.sin(a):.3f}\n")
PY

browse() {  # browse WHAT URL ARGS...: chromium headless with software WebGL
  local what="$1" url="$2"; shift 2
  timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-dev-shm-usage --use-angle=swiftshader \
    --enable-unsafe-swiftshader --user-data-dir="$tmp/profile-$what" --window-size=900,600 \
    --virtual-time-budget=10000 "$@" "$url" 2>"$tmp/chromium-$what.log"
}
status_of() { grep -o 'id="view3d-status">[^<]*' | sed 's/.*>//'; }

"$PY" "$SCRIPT" "$run" --web-dir "$WEB" > "$tmp/report.log" 2>&1 || fail "make_report.py: $(cat "$tmp/report.log")"
grep -q "id='view3d'" "$run/report.html" || fail "report.html has no 3-D view"
grep -q "https\?://" <(grep -o "<script src=[^>]*>" "$run/report.html") && fail "the report loads a script from the network"
status="$(browse dom "file://$run/report.html" --dump-dom | status_of)"
echo "page status: $status"
[ "$status" = "ok: 7200 map points, 600 trajectory samples, 6 goals, 2 re-positions, 1 fault events" ] ||
  fail "the page did not draw as expected: '$status' ($(grep -i error "$tmp/chromium-dom.log" | grep -v dbus | tail -3))"

browse shot "file://$run/report.html#view3d" --screenshot="$tmp/view.png" >/dev/null
[ -s "$tmp/view.png" ] || fail "no screenshot: $(tail -3 "$tmp/chromium-shot.log")"
"$PY" - "$tmp/view.png" <<'PY' || exit 1
import sys
import matplotlib.image as mpimg
img = mpimg.imread(sys.argv[1])[:, :, :3]
h, w, _ = img.shape
view = img[: int(h * 0.8)]  # the view fills the window's top
bg = view[2, 2]
differs = (abs(view - bg).sum(axis=2) > 0.05).mean()
colours = len({tuple((p * 255).astype(int)) for p in view.reshape(-1, 3)[::7]})
print(f"screenshot {w}x{h}: {100 * differs:.1f} % of the view drawn, {colours} colours")
assert differs > 0.02, "the canvas is blank"
assert colours > 30, "the canvas holds almost no colours"
PY

# A three.js that throws: the page must say so.
mkdir -p "$tmp/broken/three/build" "$tmp/broken/three/examples/js/controls"
echo 'throw new Error("broken three.js");' > "$tmp/broken/three/build/three.min.js"
: > "$tmp/broken/three/examples/js/controls/OrbitControls.js"
"$PY" "$SCRIPT" "$run" --out "$run/broken.html" --web-dir "$tmp/broken" > /dev/null 2>&1 || fail "make_report.py (broken three.js)"
status="$(browse broken "file://$run/broken.html" --dump-dom | status_of)"
echo "broken page status: $status"
case "$status" in error:*) ;; *) fail "a script error went unreported: '$status'" ;; esac

# No three.js: a report all the same, saying why it has no 3-D view.
"$PY" "$SCRIPT" "$run" --out "$run/plain.html" --web-dir "$tmp/nothing" > /dev/null 2> "$tmp/plain.log" || fail "make_report.py without three.js"
grep -q "Not drawn: three.js not found" "$run/plain.html" || fail "the report does not say why it has no 3-D view"
echo "ok: the 3-D view loads, draws and reports errors in headless Chromium"
