// Reads RUN_DIR/mission.mcap with the MCAP reference reader (@mcap/core),
// as Foxglove would, and checks it against the run's other records:
//   - the file reads record by record (McapStreamReader) and through its
//     summary and indexes (McapIndexedReader);
//   - every topic of the mission is a channel, with message encoding "cdr"
//     and an "omgidl" schema named mcq::msg::<Type>;
//   - per channel, the summary's statistics, the indexed read and the
//     record-by-record read count the same messages;
//   - scans: as many distinct ones (by stamp) as the simulator published
//     (sim/machine.txt "scans:"; it re-offers its first step, scan included,
//     until a flight answers, and the log holds every copy received);
//     statuses: at least telemetry.csv's rows;
//   - the first message of each channel decodes with its schema
//     (@foxglove/omgidl-parser + @foxglove/omgidl-serialization) and its
//     Stamp, where it has one, is the message's publish time.
// usage: node check_mission_mcap.mjs RUN_DIR     exit 0 ok, 1 a check failed
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { open, readFile } from "node:fs/promises";
import path from "node:path";

const runDir = process.argv[2];
if (!runDir) {
  console.error("usage: node check_mission_mcap.mjs RUN_DIR");
  process.exit(2);
}
const file = path.join(runDir, "mission.mcap");

// Topic -> type; traffic: must carry messages in a whole mission run (the
// map is fetched after the recorder has ended, a nominal run may have no
// simulator events, and a command is volatile: one written by a short-lived
// `mcq_ground start` before it matched the recorder is not seen by it; the
// plan is kept for late readers only while `mcq_ground upload` lives, which
// ends at the flight's ack, so a recorder whose secure handshake with it
// finished later has none; the flight's plan ack, kept by the flight, is
// always there).
const TOPICS = {
  "mcq/sim/clock": ["SimClock", true],
  "mcq/vehicle/state": ["VehicleState", true],
  "mcq/vehicle/imu": ["ImuSample", true],
  "mcq/sensors/lidar": ["LidarScan", true],
  "mcq/vehicle/battery": ["BatteryState", true],
  "mcq/sim/event": ["Event", false],
  "mcq/actuators/command": ["ActuatorCommand", true],
  "mcq/mission/plan": ["MissionPlan", false],
  "mcq/mission/plan_ack": ["PlanAck", true],
  "mcq/mission/command": ["MissionCommand", false],
  "mcq/mission/command_ack": ["CommandAck", true],
  "mcq/mission/status": ["MissionStatus", true],
  "mcq/flight/event": ["Event", true],
  "mcq/map/request": ["MapRequest", false],
  "mcq/map/chunk": ["MapChunk", false],
  // The ground link (the recorder's own heartbeats; requests and replies only after a gap).
  "mcq/ground/heartbeat": ["GroundHeartbeat", true],
  "mcq/downlink/request": ["DownlinkRequest", false],
  "mcq/downlink/reply": ["DownlinkReply", false],
  // The flight's copies for the live view, 1 Hz of mission time.
  "mcq/view/frontiers": ["FrontierSets", true],
  "mcq/view/path": ["PlannedPath", false],
  "mcq/view/map": ["MapCells", true],
};

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures += 1;
}

const fh = await open(file, "r");
const size = (await fh.stat()).size;
const readable = {
  size: async () => BigInt(size),
  read: async (offset, length) => {
    const buf = Buffer.alloc(Number(length));
    await fh.read(buf, 0, Number(length), Number(offset));
    return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
  },
};

// 1. Record by record, from the magic to the magic.
const streamCounts = new Map();
const recordTypes = new Map();
{
  const stream = new McapStreamReader({ validateCrcs: true });
  const buf = Buffer.alloc(8 << 20);
  let pos = 0;
  for (;;) {
    const { bytesRead } = await fh.read(buf, 0, buf.length, pos);
    if (bytesRead === 0) break;
    pos += bytesRead;
    stream.append(new Uint8Array(buf.buffer.slice(0, bytesRead)));
    for (let rec; (rec = stream.nextRecord()); ) {
      recordTypes.set(rec.type, (recordTypes.get(rec.type) ?? 0) + 1);
      if (rec.type === "Message") streamCounts.set(rec.channelId, (streamCounts.get(rec.channelId) ?? 0) + 1);
    }
  }
  check(stream.done(), `${file} (${size} bytes) reads record by record to the closing magic`);
  console.log(`     records: ${[...recordTypes].map(([t, n]) => `${t} ${n}`).join(", ")}`);
}

// 2. Through the summary, as Foxglove opens it.
const reader = await McapIndexedReader.Initialize({ readable });
check(reader.statistics !== undefined, "the summary has statistics");
const byTopic = new Map();
for (const ch of reader.channelsById.values()) byTopic.set(ch.topic, ch);
for (const [topic, [type]] of Object.entries(TOPICS)) {
  const ch = byTopic.get(topic);
  check(ch !== undefined, `channel ${topic}`);
  if (!ch) continue;
  const schema = reader.schemasById.get(ch.schemaId);
  check(ch.messageEncoding === "cdr", `  ${topic}: message encoding cdr (${ch.messageEncoding})`);
  check(schema !== undefined && schema.encoding === "omgidl" && schema.name === `mcq::msg::${type}` &&
        schema.data.byteLength > 0,
        `  ${topic}: schema mcq::msg::${type}, omgidl (${schema?.name}, ${schema?.encoding}, ${schema?.data.byteLength} bytes)`);
}

const indexedCounts = new Map();
const first = new Map();
const scanStamps = new Set();
for await (const m of reader.readMessages()) {
  indexedCounts.set(m.channelId, (indexedCounts.get(m.channelId) ?? 0) + 1);
  if (reader.channelsById.get(m.channelId).topic === "mcq/sensors/lidar") scanStamps.add(m.publishTime);
  if (!first.has(m.channelId)) first.set(m.channelId, m);
}
const counts = {};
for (const ch of reader.channelsById.values()) {
  const stat = Number(reader.statistics?.channelMessageCounts.get(ch.id) ?? 0n);
  const idx = indexedCounts.get(ch.id) ?? 0;
  const str = streamCounts.get(ch.id) ?? 0;
  counts[ch.topic] = idx;
  check(stat === idx && idx === str, `  ${ch.topic}: ${idx} messages (statistics ${stat}, indexed ${idx}, records ${str})`);
  if (TOPICS[ch.topic]?.[1]) check(idx > 0, `  ${ch.topic}: has messages`);
}
check(Number(reader.statistics?.messageCount ?? -1n) === [...indexedCounts.values()].reduce((a, b) => a + b, 0),
      "statistics: total message count");

// 3. Against the run's other records.
const machine = await readFile(path.join(runDir, "sim", "machine.txt"), "utf8");
const scans = Number(/^scans:\s*(\d+)/m.exec(machine)?.[1] ?? NaN);
check(scanStamps.size === scans,
      `scans: ${scanStamps.size} distinct recorded (${counts["mcq/sensors/lidar"]} messages), ${scans} published (sim/machine.txt)`);
const telemetryRows = (await readFile(path.join(runDir, "telemetry.csv"), "utf8")).trim().split("\n").length - 1;
check(counts["mcq/mission/status"] >= telemetryRows,
      `statuses: ${counts["mcq/mission/status"]} recorded >= ${telemetryRows} telemetry.csv rows`);

// 4. One message of each channel decodes with its schema.
for (const [id, m] of first) {
  const ch = reader.channelsById.get(id);
  const schema = reader.schemasById.get(ch.schemaId);
  try {
    const defs = parseIDL(new TextDecoder().decode(schema.data));
    const msg = new MessageReader(schema.name, defs).readMessage(m.data);
    let detail = `${m.data.byteLength} bytes`;
    if (msg.stamp !== undefined) {
      const t = BigInt(msg.stamp.t_ns);
      check(t <= 0n || t === m.publishTime, `  ${ch.topic}: stamp ${t} ns is the publish time ${m.publishTime}`);
    }
    if (ch.topic === "mcq/sensors/lidar") {
      detail += `, ${msg.points.length} points`;
      check(msg.points.length > 0 && m.data.byteLength >= 16 * msg.points.length,
            `  ${ch.topic}: points decode (${msg.points.length}, 16 bytes each)`);
    }
    check(true, `  ${ch.topic}: first message decodes as ${schema.name} (${detail})`);
  } catch (e) {
    check(false, `  ${ch.topic}: first message decodes as ${schema.name}: ${e.message}`);
  }
}

await fh.close();
console.log(failures === 0 ? "ok: mission.mcap is complete" : `${failures} checks failed`);
process.exit(failures === 0 ? 0 : 1);
