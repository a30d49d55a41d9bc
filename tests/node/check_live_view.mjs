// Connects to a live view (mcq_ground view, docs/foxglove.md) with Foxglove's
// own WebSocket client (@foxglove/ws-protocol's FoxgloveClient over `ws`),
// as Foxglove does, and checks what it serves:
//   - the server selects the subprotocol foxglove.websocket.v1 and sends
//     serverInfo, then advertises every channel of the view, each JSON-encoded
//     with a JSON schema of the expected name that parses;
//   - subscribed to every channel, each delivers messages that decode as JSON
//     of their schema, with fields that make sense: finite poses with a unit
//     quaternion, a world -> body transform, a lidar scan and the occupied map
//     as foxglove.PointCloud with more than zero packed float32 points (all
//     finite), a trajectory of finite poses, a goal sphere, both frontier
//     sets as spheres (at least one set non-empty), a D*+ path of two or more
//     points, and a mission status with a known phase, battery in 0..1 and
//     explored volume > 0.
// usage: node check_live_view.mjs ws://127.0.0.1:PORT [TIMEOUT_S [WATCH_S]]   exit 0 ok, 1 a check failed
// With WATCH_S it stays subscribed that long after connecting (not stopping
// once every channel has shown something) and reports each channel's
// messages a wall second and their mean size (docs/foxglove.md's figures).
import wsProtocol from "@foxglove/ws-protocol"; // CommonJS: its named exports come through the default one
const { FoxgloveClient } = wsProtocol;
import WebSocket from "ws";

const url = process.argv[2];
const timeoutS = Number(process.argv[3] ?? 300);
const watchS = process.argv[4] === undefined ? 0 : Number(process.argv[4]);
if (!url) {
  console.error("usage: node check_live_view.mjs ws://HOST:PORT [TIMEOUT_S]");
  process.exit(2);
}

const expected = {
  "/mcq/vehicle/pose": "foxglove.PoseInFrame",
  "/mcq/tf": "foxglove.FrameTransform",
  "/mcq/lidar": "foxglove.PointCloud",
  "/mcq/map/occupied": "foxglove.PointCloud",
  "/mcq/trajectory": "foxglove.PosesInFrame",
  "/mcq/goal": "foxglove.SceneUpdate",
  "/mcq/frontiers/direct": "foxglove.SceneUpdate",
  "/mcq/frontiers/indirect": "foxglove.SceneUpdate",
  "/mcq/path": "foxglove.SceneUpdate",
  "/mcq/status": "mcq.MissionStatus",
};
const phases = new Set(["idle", "takeoff", "explore", "reposition", "paused", "homing", "landing", "landed", "aborted", "failsafe"]);

const failures = [];
const fail = (what) => {
  failures.push(what);
  console.error(`FAIL: ${what}`);
};
const finite = (...xs) => xs.every((x) => typeof x === "number" && Number.isFinite(x));
const finiteVec = (v) => v && finite(v.x, v.y, v.z);
const unitQuat = (q) => q && finite(q.x, q.y, q.z, q.w) && Math.abs(Math.hypot(q.x, q.y, q.z, q.w) - 1) < 1e-3;
const finitePose = (p) => p && finiteVec(p.position) && unitQuat(p.orientation);
const time = (t) => t && Number.isInteger(t.sec) && t.sec >= 0 && Number.isInteger(t.nsec) && t.nsec >= 0 && t.nsec < 1e9;

// A foxglove.PointCloud's packed float32 x, y, z: the points, or a reason.
function cloudPoints(m) {
  if (m.point_stride !== 12) return `point_stride ${m.point_stride}, not 12`;
  const names = (m.fields ?? []).map((f) => `${f.name}@${f.offset}:${f.type}`).join(",");
  if (names !== "x@0:7,y@4:7,z@8:7") return `fields ${names}`;
  const bytes = Buffer.from(m.data, "base64");
  if (bytes.length % 12 !== 0) return `${bytes.length} data bytes, not a multiple of 12`;
  const pts = [];
  for (let i = 0; i < bytes.length; i += 12) pts.push([bytes.readFloatLE(i), bytes.readFloatLE(i + 4), bytes.readFloatLE(i + 8)]);
  if (!pts.every((p) => finite(...p))) return "a point is not finite";
  return pts;
}
function entity(m) {
  if (!Array.isArray(m.entities) || m.entities.length !== 1) return undefined;
  const e = m.entities[0];
  return e.frame_id === "world" && Array.isArray(e.spheres) && Array.isArray(e.lines) ? e : undefined;
}

// Per topic: a check of one message that says whether it shows what the
// channel is for (true), is well formed but shows nothing yet (false: wait
// for more), or is wrong (a string: a failure).
const checks = {
  "/mcq/vehicle/pose": (m) => (m.frame_id === "world" && time(m.timestamp) && finitePose(m.pose) ? true : "not a finite pose in world"),
  "/mcq/tf": (m) =>
    m.parent_frame_id === "world" && m.child_frame_id === "body" && finiteVec(m.translation) && unitQuat(m.rotation)
      ? true
      : "not a finite world -> body transform",
  "/mcq/lidar": (m) => {
    if (m.frame_id !== "body" || !finitePose(m.pose)) return "scan not in body at a finite pose";
    const pts = cloudPoints(m);
    return typeof pts === "string" ? pts : pts.length > 0;
  },
  "/mcq/map/occupied": (m) => {
    if (m.frame_id !== "world") return "map not in world";
    const pts = cloudPoints(m);
    return typeof pts === "string" ? pts : pts.length > 0;
  },
  "/mcq/trajectory": (m) => {
    if (m.frame_id !== "world" || !Array.isArray(m.poses)) return "no poses in world";
    if (!m.poses.every(finitePose)) return "a trajectory pose is not finite";
    return m.poses.length >= 2;
  },
  "/mcq/goal": (m) => {
    const e = entity(m);
    if (!e) return "not one entity in world";
    return e.spheres.length === 1 && finitePose(e.spheres[0].pose);
  },
  "/mcq/frontiers/direct": (m) => {
    const e = entity(m);
    if (!e || e.id !== "direct") return "not the entity 'direct' in world";
    if (!e.spheres.every((s) => finitePose(s.pose))) return "a frontier is not finite";
    frontierCounts.direct = Math.max(frontierCounts.direct, e.spheres.length);
    return true;
  },
  "/mcq/frontiers/indirect": (m) => {
    const e = entity(m);
    if (!e || e.id !== "indirect") return "not the entity 'indirect' in world";
    if (!e.spheres.every((s) => finitePose(s.pose))) return "a frontier is not finite";
    frontierCounts.indirect = Math.max(frontierCounts.indirect, e.spheres.length);
    return true;
  },
  "/mcq/path": (m) => {
    const e = entity(m);
    if (!e || e.id !== "path") return "not the entity 'path' in world";
    if (e.lines.length === 0) return false;
    const pts = e.lines[0].points;
    if (!pts.every(finiteVec)) return "a path point is not finite";
    return e.lines[0].type === 0 && pts.length >= 2;
  },
  "/mcq/status": (m) => {
    if (!phases.has(m.phase)) return `phase "${m.phase}"`;
    if (!finite(m.battery_soc) || m.battery_soc < 0 || m.battery_soc > 1) return `battery_soc ${m.battery_soc}`;
    if (!finite(m.explored_volume_m3) || m.explored_volume_m3 < 0) return `explored_volume_m3 ${m.explored_volume_m3}`;
    return m.explored_volume_m3 > 0;
  },
};
const frontierCounts = { direct: 0, indirect: 0 };
const seen = {}; // topic -> { messages, shown: first message that showed something, detail }
const done = () =>
  Object.keys(expected).every((t) => seen[t]?.shown) && frontierCounts.direct + frontierCounts.indirect > 0;

const deadline = Date.now() + timeoutS * 1000;
let serverInfo;
let advertised = false;

let connectedAt;
function summary() {
  const wall = connectedAt ? (Date.now() - connectedAt) / 1000 : 0;
  for (const topic of Object.keys(expected)) {
    const s = seen[topic];
    const rate = s ? `, ${(s.messages / wall).toFixed(1)}/s, mean ${(s.bytes / s.messages / 1024).toFixed(1)} KiB` : "";
    console.log(`${topic}: ${s ? s.messages : 0} messages in ${wall.toFixed(1)} s${rate}${s?.shown ? `, ${s.detail}` : ", none showing anything"}`);
  }
  console.log(`frontier spheres seen at most: direct ${frontierCounts.direct}, indirect ${frontierCounts.indirect}`);
}

function describe(topic, m) {
  switch (topic) {
    case "/mcq/lidar":
    case "/mcq/map/occupied":
      return `${cloudPoints(m).length} points`;
    case "/mcq/trajectory":
      return `${m.poses.length} poses`;
    case "/mcq/path":
      return `${m.entities[0].lines[0].points.length} path points`;
    case "/mcq/status":
      return `phase ${m.phase}, ${m.explored_volume_m3.toFixed(0)} m^3, battery ${(100 * m.battery_soc).toFixed(1)} %`;
    default:
      return "ok";
  }
}

function connect() {
  return new Promise((resolve) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const client = new FoxgloveClient({ ws });
    const channels = new Map(); // subscription id -> channel
    let opened = false;
    client.on("open", () => {
      opened = true;
      connectedAt = Date.now();
      if (watchS > 0) setTimeout(() => client.close(), watchS * 1000);
      if (ws.protocol !== "foxglove.websocket.v1") fail(`subprotocol "${ws.protocol}" selected`);
    });
    client.on("error", () => {});
    client.on("close", () => resolve({ opened }));
    client.on("serverInfo", (info) => {
      serverInfo = info;
    });
    client.on("status", (s) => console.log(`server status (level ${s.level}): ${s.message}`));
    client.on("advertise", (list) => {
      advertised = true;
      for (const [topic, schemaName] of Object.entries(expected)) {
        const c = list.find((ch) => ch.topic === topic);
        if (!c) {
          fail(`channel ${topic} not advertised`);
          continue;
        }
        if (c.encoding !== "json" || c.schemaName !== schemaName || c.schemaEncoding !== "jsonschema")
          fail(`${topic}: encoding ${c.encoding}, schema ${c.schemaName} (${c.schemaEncoding})`);
        try {
          const schema = JSON.parse(c.schema);
          if (schema.title !== schemaName) fail(`${topic}: schema titled ${schema.title}`);
        } catch (e) {
          fail(`${topic}: schema is not JSON: ${e}`);
        }
        channels.set(client.subscribe(c.id), c);
      }
    });
    client.on("message", ({ subscriptionId, timestamp, data }) => {
      const c = channels.get(subscriptionId);
      if (!c) return fail(`a message for subscription ${subscriptionId}, which was not made`);
      if (typeof timestamp !== "bigint" || timestamp < 0n) fail(`${c.topic}: receive timestamp ${timestamp}`);
      const s = (seen[c.topic] ??= { messages: 0, bytes: 0, shown: false, detail: "" });
      s.messages++;
      s.bytes += data.byteLength;
      let m;
      try {
        m = JSON.parse(new TextDecoder().decode(data));
      } catch (e) {
        return fail(`${c.topic}: message is not JSON: ${e}`);
      }
      const r = checks[c.topic](m);
      if (typeof r === "string") fail(`${c.topic}: ${r}`);
      else if (r && !s.shown) {
        s.shown = true;
        s.detail = describe(c.topic, m);
      }
      if ((done() && watchS === 0) || failures.length > 0) client.close();
    });
    setTimeout(() => client.close(), Math.max(0, deadline - Date.now()));
  });
}

// The view may not be listening yet: try again until the deadline.
for (;;) {
  const { opened } = await connect();
  if (opened || Date.now() >= deadline) {
    if (!opened) fail(`could not connect to ${url} within ${timeoutS} s`);
    break;
  }
  await new Promise((r) => setTimeout(r, 250));
}
if (!serverInfo) fail("no serverInfo");
else console.log(`server: ${serverInfo.name}, capabilities [${serverInfo.capabilities}]`);
if (!advertised) fail("no advertise");
if (failures.length === 0 && !done()) {
  for (const t of Object.keys(expected)) if (!seen[t]?.shown) fail(`${t}: no message showing anything within ${timeoutS} s`);
  if (frontierCounts.direct + frontierCounts.indirect === 0) fail("both frontier sets stayed empty");
}
summary();
process.exit(failures.length === 0 ? 0 : 1);
