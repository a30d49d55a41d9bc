"""The mission report's interactive 3-D view: the map's occupied cells, the
trajectory coloured by phase, the goals, the re-positions and the fault
events, drawn by three.js (ground/report/web, pinned) inlined into
report.html with the data, so the page needs no network and no server.

html_section() returns the HTML of the section, or None and the reason.
The drawing code is view3d.js; this module only packs the data.
"""
import base64
import html
import json
import math
import os
import re
import struct

from report_common import column, read_csv, to_float

# One colour per phase (docs/mission.md); other phases are grey.
PHASE_COLOURS = {
    "idle": "#9e9e9e", "takeoff": "#8e24aa", "explore": "#1e88e5", "reposition": "#fb8c00",
    "homing": "#43a047", "landing": "#00897b", "landed": "#616161", "failsafe": "#e53935",
    "abort": "#b71c1c",
}
OTHER_PHASE = "#bdbdbd"
MAX_MAP_POINTS = 150000   # a browser draws 150k points at once without strain
MAX_TRACK_POINTS = 20000
FAULT_SEVERITIES = {"warn", "warning", "error", "fatal"}
POINT_RE = re.compile(r"\(\s*(-?[0-9.eE+-]+)\s*,\s*(-?[0-9.eE+-]+)\s*,\s*(-?[0-9.eE+-]+)\s*\)")


def three_sources(web_dir):
    """(three.min.js text, OrbitControls.js text), or raises OSError naming the file."""
    if not web_dir:
        raise OSError("no three.js folder given (build the project: ground/report/web)")
    paths = [os.path.join(web_dir, "three", "build", "three.min.js"),
             os.path.join(web_dir, "three", "examples", "js", "controls", "OrbitControls.js")]
    out = []
    for p in paths:
        if not os.path.isfile(p):
            raise OSError(f"three.js not found: {p} (the build installs it with npm ci)")
        with open(p, encoding="utf-8") as f:
            out.append(f.read())
    return out[0], out[1]


def read_map_xyz(run_dir):
    """Occupied cell centres (x, y, z) of the run's map, at most MAX_MAP_POINTS (evenly thinned)."""
    pts = []
    csv_path = os.path.join(run_dir, "map_points.csv")
    xyz_path = os.path.join(run_dir, "map.xyz")
    if os.path.isfile(csv_path):
        cols, rows = read_csv(csv_path, [])
        names = [("x_m", "y_m", "z_m"), ("x", "y", "z")]
        for n in names:
            if all(c in cols for c in n):
                xs, ys, zs = (column(rows, c) for c in n)
                pts = [p for p in zip(xs, ys, zs) if all(math.isfinite(v) for v in p)]
                break
    elif os.path.isfile(xyz_path):
        with open(xyz_path, encoding="utf-8", errors="replace") as f:
            for line in f:
                parts = line.split()
                if len(parts) >= 3:
                    p = tuple(to_float(v) for v in parts[:3])
                    if all(math.isfinite(v) for v in p):
                        pts.append(p)
    step = max(1, math.ceil(len(pts) / MAX_MAP_POINTS))
    return pts[::step], len(pts)


def _f32(values):
    return base64.b64encode(struct.pack(f"<{len(values)}f", *values)).decode("ascii")


def _u8(values):
    return base64.b64encode(bytes(values)).decode("ascii")


def _track(cols, rows):
    """Trajectory vertices and their phase indices, thinned but keeping every phase change."""
    if not all(c in cols for c in ("x_m", "y_m", "z_m")):
        return [], [], []
    phases = []
    verts, idx = [], []
    has_phase = "phase" in cols
    keep_every = max(1, len(rows) // MAX_TRACK_POINTS)
    last_phase = None
    for i, r in enumerate(rows):
        p = tuple(to_float(r.get(c)) for c in ("x_m", "y_m", "z_m"))
        if not all(math.isfinite(v) for v in p):
            continue
        ph = (r.get("phase") or "") if has_phase else ""
        if ph not in phases:
            phases.append(ph)
        if ph != last_phase or i % keep_every == 0 or i == len(rows) - 1:
            verts.extend(p)
            idx.append(phases.index(ph))
            last_phase = ph
    return verts, idx, phases


def _position_at(ts, xyz, t):
    """The vehicle's position at time t (the last sample at or before it)."""
    best = None
    for ti, p in zip(ts, xyz):
        if ti <= t:
            best = p
        else:
            break
    return best if best is not None else (xyz[0] if xyz else None)


def scene_data(cols, rows, events, map_pts, map_total):
    verts, idx, phases = _track(cols, rows)
    ts = [to_float(r.get("t_s")) for r in rows]
    xyz = [tuple(to_float(r.get(c)) for c in ("x_m", "y_m", "z_m")) for r in rows]
    pairs = [(t, p) for t, p in zip(ts, xyz) if math.isfinite(t) and all(math.isfinite(v) for v in p)]
    ts, xyz = [t for t, _ in pairs], [p for _, p in pairs]
    goals = []
    if all(c in cols for c in ("goal_x_m", "goal_y_m", "goal_z_m")):
        last = None
        for r in rows:
            g = tuple(to_float(r.get(c)) for c in ("goal_x_m", "goal_y_m", "goal_z_m"))
            if all(math.isfinite(v) for v in g) and g != last:
                goals.extend(g)
                last = g
    repositions, faults, fault_texts = [], [], []
    for ev in events or []:
        t = to_float(ev.get("t_s"))
        code = (ev.get("code") or "").strip()
        sev = (ev.get("severity") or "").strip().lower()
        text = ev.get("text") or ""
        if code == "reposition":
            m = POINT_RE.search(text)
            p = tuple(float(v) for v in m.groups()) if m else (_position_at(ts, xyz, t) if math.isfinite(t) else None)
            if p:
                repositions.extend(p)
        elif sev in FAULT_SEVERITIES or code.startswith("fault") or code == "collision":
            p = _position_at(ts, xyz, t) if math.isfinite(t) else None
            if p:
                faults.extend(p)
                fault_texts.append(f"t={t:.1f} s {code}: {text}"[:160])
    flat = [v for p in map_pts for v in p]
    return {
        "map": {"positions": _f32(flat), "count": len(map_pts), "total": map_total},
        "track": {"positions": _f32(verts), "phase": _u8(idx), "count": len(idx),
                  "phases": phases, "colours": [PHASE_COLOURS.get(p, OTHER_PHASE) for p in phases]},
        "goals": {"positions": _f32(goals), "count": len(goals) // 3},
        "repositions": {"positions": _f32(repositions), "count": len(repositions) // 3},
        "faults": {"positions": _f32(faults), "count": len(faults) // 3, "texts": fault_texts},
        "start": list(xyz[0]) if xyz else None,
    }


def _legend(data):
    e = html.escape
    items = [f"<span style='color:{c}'>&#9632;</span> {e(p or 'no phase')}"
             for p, c in zip(data["track"]["phases"], data["track"]["colours"])]
    items += ["<span style='color:#cfd8dc'>&#9679;</span> map (occupied cells, coloured by height)",
              f"<span style='color:#ffffff'>&#9679;</span> goals ({data['goals']['count']})",
              f"<span style='color:#00e5ff'>&#9679;</span> re-positions ({data['repositions']['count']})",
              f"<span style='color:#ff1744'>&#9679;</span> fault events ({data['faults']['count']})",
              "<span style='color:#76ff03'>&#9679;</span> take-off point"]
    return " &nbsp; ".join(items)


def html_section(web_dir, cols, rows, events, run_dir):
    """(HTML of the 3-D section, None) or (None, why it is left out)."""
    try:
        three, orbit = three_sources(web_dir)
    except OSError as err:
        return None, str(err)
    map_pts, total = read_map_xyz(run_dir)
    data = scene_data(cols, rows, events, map_pts, total)
    if data["track"]["count"] == 0 and data["map"]["count"] == 0:
        return None, "no positions in telemetry.csv and no map points: nothing to draw"
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "view3d.js"), encoding="utf-8") as f:
        view_js = f.read()
    thinned = (f" (every {math.ceil(total / len(map_pts))}th of {total})"
               if map_pts and total > len(map_pts) else "")
    # "</" may not appear inside a script element's text.
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    return "\n".join([
        "<h2 id='view3d-title'>3-D view</h2>",
        f"<p class='view3d-legend'>{_legend(data)}</p>",
        "<div id='view3d' style='width:100%;height:600px;background:#111;position:relative'></div>",
        f"<p><em>Drag to turn, scroll to zoom, right-drag to pan; {data['map']['count']} map points{thinned}, "
        f"{data['track']['count']} trajectory samples. Open report.html#view3d for the view alone. "
        "Status: <span id='view3d-status'>loading</span></em></p>",
        # Errors of any script of the section (three.js's included) are kept
        # from here on; view3d.js reports them in the status.
        "<script>window.MCQ_VIEW3D_ERRORS=[];window.addEventListener('error',function(e){"
        "window.MCQ_VIEW3D_ERRORS.push(e.message)});(function(){var ce=console.error;console.error=function(){"
        "window.MCQ_VIEW3D_ERRORS.push(Array.prototype.join.call(arguments,' '));ce.apply(console,arguments)}})();"
        "</script>",
        f"<script>window.MCQ_VIEW3D={payload};</script>",
        f"<script>{three}</script>",
        f"<script>{orbit}</script>",
        f"<script>{view_js}</script>",
    ]), None
