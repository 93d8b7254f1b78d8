// node validate.mjs FILE.mcap [EXPECTED.json COMPRESSION | --csv trajectory.csv] [--viz] [--min-states N]
// Checks FILE.mcap with Foxglove's own libraries: @mcap/core's indexed reader
// (chunk CRCs validated; summary and data-section CRCs recomputed with
// @foxglove/crc), a full pass of the stream reader, every channel's schema
// parsed by @foxglove/omgidl-parser, every message decoded by
// @foxglove/omgidl-serialization and compared exactly with EXPECTED.json
// (written by kairos-mcap-sample); without EXPECTED.json every message is
// only decoded (a kairos run's run.mcap); with --csv every decoded
// VehicleState of a logged (step, id) must equal the measured state of that
// trajectory.csv row (printed with %.9g, so to 1e-8 relative); with --viz
// the Foxglove channels (mcap/foxglove_view.hpp) must be there: a SceneUpdate
// and a FrameTransforms at least every 1/40 s of sim time (50 Hz written),
// each transform world -> vehicle_<i> equal to a recorded VehicleState of
// vehicle i, each scene with every vehicle's body and path, each plot value's
// thrust equal to a recorded Command's; with --min-states N at least N
// VehicleState messages. Exit 0 ok, 1 a check failed, 2 the tools
// or the file could not be used, 3 bad usage.
import { readFile } from "node:fs/promises";

let core, support, parser, serialization, crc;
try {
  core = await import("@mcap/core");
  support = await import("@mcap/support");
  parser = await import("@foxglove/omgidl-parser");
  serialization = await import("@foxglove/omgidl-serialization");
  crc = await import("@foxglove/crc");
} catch (e) {
  console.error(`validate: Foxglove npm packages missing (${e.code ?? e.message}): run scripts/setup-deps.sh`);
  process.exit(2);
}

const viz = process.argv.includes("--viz");
const minAt = process.argv.indexOf("--min-states");
const minStates = minAt > 0 ? Number(process.argv[minAt + 1]) : 0;
const args = process.argv.slice(2).filter((a, i, all) => a !== "--viz" && a !== "--min-states" && all[i - 1] !== "--min-states");
const csvPath = args[1] === "--csv" ? args[2] : undefined;
const [file, expectedPath, compression] = csvPath ? [args[0]] : args;
if (!file || (args[1] === "--csv" && !csvPath) || (expectedPath && !["none", "lz4", "zstd"].includes(compression))) {
  console.error("usage: node validate.mjs FILE.mcap [EXPECTED.json none|lz4|zstd | --csv trajectory.csv]");
  process.exit(3);
}

const failures = [];
function fail(msg) {
  failures.push(msg);
}

// Exact comparison: numbers with Object.is (bitwise for doubles, -0 != 0),
// 64-bit integers (BigInt when decoded) against their decimal strings.
function compare(path, got, exp) {
  if (typeof exp === "string") {
    if (typeof got !== "bigint" || got.toString() !== exp) fail(`${path}: got ${String(got)}, expected ${exp}`);
  } else if (typeof exp === "number") {
    if (!Object.is(got, exp)) fail(`${path}: got ${String(got)}, expected ${exp}`);
  } else if (Array.isArray(exp)) {
    const arr = got != null && typeof got[Symbol.iterator] === "function" && typeof got !== "string" ? Array.from(got) : null;
    if (!arr || arr.length !== exp.length) {
      fail(`${path}: got ${String(got)}, expected an array of ${exp.length}`);
      return;
    }
    exp.forEach((e, i) => compare(`${path}[${i}]`, arr[i], e));
  } else {
    if (got == null || typeof got !== "object") {
      fail(`${path}: got ${String(got)}, expected a struct`);
      return;
    }
    const gk = Object.keys(got).sort().join(",");
    const ek = Object.keys(exp).sort().join(",");
    if (gk !== ek) fail(`${path}: fields {${gk}}, expected {${ek}}`);
    for (const k of Object.keys(exp)) compare(`${path}.${k}`, got[k], exp[k]);
  }
}

let bytes, expected, csvRows;
try {
  bytes = new Uint8Array(await readFile(file));
  expected = expectedPath ? JSON.parse(await readFile(expectedPath, "utf8")) : null;
  if (csvPath) {
    const lines = (await readFile(csvPath, "utf8")).trim().split("\n");
    const head = lines[0].split(",");
    const col = (name) => {
      const i = head.indexOf(name);
      if (i < 0) throw new Error(`${csvPath}: no column ${name}`);
      return i;
    };
    const cols = {
      t_s: [col("t_s")],
      p_w: ["pm_x", "pm_y", "pm_z"].map(col),
      v_w: ["vm_x", "vm_y", "vm_z"].map(col),
      q_wb: ["qm_w", "qm_x", "qm_y", "qm_z"].map(col),
      omega_b: ["wm_x", "wm_y", "wm_z"].map(col),
    };
    const iStep = col("step");
    const iId = col("id");
    csvRows = new Map();
    for (const line of lines.slice(1)) {
      const f = line.split(",");
      const row = {};
      for (const [k, idx] of Object.entries(cols)) row[k] = idx.map((i) => Number(f[i]));
      csvRows.set(`${f[iStep]}/${f[iId]}`, row);
    }
  }
} catch (e) {
  console.error(`validate: ${e.message}`);
  process.exit(2);
}

// --viz: what the raw channels say, and the Foxglove messages to check against it.
const vizSeen = { positions: new Set(), thrusts: new Set(), ids: new Set(), tf: [], scenes: [], plots: [], lastT: 0 };
function vizCollect(d, v, m) {
  if (d.schema === "kairos::msg::VehicleState") {
    vizSeen.positions.add(`${v.id}:${Array.from(v.p_w).join(",")}`);
    vizSeen.ids.add(v.id);
    vizSeen.lastT = Math.max(vizSeen.lastT, v.t_s);
  } else if (d.schema === "kairos::msg::Command") vizSeen.thrusts.add(`${v.id}:${v.thrust_n}`);
  else if (d.schema === "foxglove::FrameTransforms") vizSeen.tf.push(v);
  else if (d.schema === "foxglove::SceneUpdate") vizSeen.scenes.push({ v, t: Number(m.publishTime) / 1e9 });
  else if (d.schema === "kairos::viz::VehiclePlot") vizSeen.plots.push(v);
}
function vizCheck() {
  if (vizSeen.ids.size === 0) fail("--viz: no VehicleState in the file");
  const want = Math.floor(vizSeen.lastT * 40);
  if (vizSeen.scenes.length < want) fail(`${vizSeen.scenes.length} SceneUpdate messages over ${vizSeen.lastT} s of sim time, expected at least ${want}`);
  if (vizSeen.tf.length !== vizSeen.scenes.length) fail(`${vizSeen.tf.length} FrameTransforms, ${vizSeen.scenes.length} SceneUpdates`);
  for (const f of vizSeen.tf)
    for (const t of f.transforms) {
      const id = Number(t.child_frame_id.replace("vehicle_", ""));
      const p = t.translation;
      if (t.parent_frame_id !== "world" || !vizSeen.positions.has(`${id}:${p.x},${p.y},${p.z}`))
        fail(`transform ${t.parent_frame_id} -> ${t.child_frame_id} at (${p.x}, ${p.y}, ${p.z}): no such recorded state`);
    }
  for (const { v } of vizSeen.scenes) {
    const ids = new Set(v.entities.map((e) => e.id));
    for (const id of vizSeen.ids)
      for (const e of [`vehicle_${id}`, `path_${id}`]) if (!ids.has(e)) fail(`a SceneUpdate without entity ${e}`);
    const body = v.entities.find((e) => e.id.startsWith("vehicle_"));
    if (body && (body.cubes.length !== 1 || body.arrows.length !== 1)) fail(`entity ${body.id}: not one body and one thrust axis`);
  }
  for (const p of vizSeen.plots)
    if (!vizSeen.thrusts.has(`${p.id}:${p.thrust_n}`) && p.thrust_n !== 0) fail(`plot of vehicle ${p.id}: thrust ${p.thrust_n} is no recorded command's`);
  if (vizSeen.plots.length < want * vizSeen.ids.size) fail(`${vizSeen.plots.length} plot messages, expected at least ${want * vizSeen.ids.size}`);
  if (failures.length === 0)
    console.log(`validate: Foxglove channels: ${vizSeen.scenes.length} scenes, ${vizSeen.plots.length} plot values, transforms equal to recorded states`);
}

const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};

try {
  const decompressHandlers = await support.loadDecompressHandlers();
  const reader = await core.McapIndexedReader.Initialize({ readable, decompressHandlers });

  // CRCs of the data section and of the summary section, recomputed.
  if (!reader.dataSectionCrc) fail("Data End carries no data-section CRC");
  else if (crc.crc32(bytes.subarray(0, Number(reader.dataEndOffset))) !== reader.dataSectionCrc)
    fail("data-section CRC mismatch");
  const footerOffset = bytes.byteLength - 8 - (1 + 8 + 20);
  if (!reader.footer.summaryCrc) fail("Footer carries no summary CRC");
  else if (crc.crc32(bytes.subarray(Number(reader.footer.summaryStart), footerOffset + 1 + 8 + 16)) !== reader.footer.summaryCrc)
    fail("summary CRC mismatch");

  // Chunks: several, all with the requested compression and message indexes.
  const want = compression === "none" ? "" : compression;
  if (expected && reader.chunkIndexes.length < 2) fail(`only ${reader.chunkIndexes.length} chunk(s): chunk boundaries untested`);
  for (const ci of reader.chunkIndexes) {
    if (expected && ci.compression !== want) fail(`chunk at ${ci.chunkStartOffset} compressed '${ci.compression}', expected '${want}'`);
    // A chunk that holds only Schema and Channel records (start = end = 0, as
    // the writer marks it) has nothing to index.
    const empty = ci.messageStartTime === 0n && ci.messageEndTime === 0n && ci.messageIndexOffsets.size === 0;
    if (ci.messageIndexOffsets.size === 0 && !empty) fail(`chunk at ${ci.chunkStartOffset} has no message index`);
  }
  if (reader.statistics?.chunkCount !== reader.chunkIndexes.length) fail("Statistics.chunkCount != number of Chunk Index records");
  const total = expected ? BigInt(expected.length) : reader.statistics?.messageCount;
  if (total === undefined) fail("no Statistics record");
  else if (reader.statistics.messageCount !== total)
    fail(`Statistics.messageCount ${reader.statistics?.messageCount}, expected ${total}`);

  // Schemas parse; one decoder per channel.
  const decoders = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    if (!schema) {
      fail(`channel ${ch.topic} has no schema`);
      continue;
    }
    if (schema.encoding !== "omgidl" || ch.messageEncoding !== "cdr")
      fail(`channel ${ch.topic}: schema encoding ${schema.encoding}, message encoding ${ch.messageEncoding}`);
    const defs = parser.parseIDL(new TextDecoder().decode(schema.data));
    decoders.set(id, { topic: ch.topic, schema: schema.name, reader: new serialization.MessageReader(schema.name, defs) });
  }

  const byKey = expected ? new Map(expected.map((e) => [`${e.topic}#${e.sequence}`, e])) : null;
  let seen = 0;
  let statesSeen = 0;
  let lastLog = -1n;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const d = decoders.get(m.channelId);
    const key = `${d?.topic}#${m.sequence}`;
    ++seen;
    if (!byKey) {
      if (!d) {
        fail(`message ${key} on an unknown channel`);
        continue;
      }
      const v = d.reader.readMessage(m.data);
      if (d.schema === "kairos::msg::VehicleState") ++statesSeen;
      if (viz) vizCollect(d, v, m);
      const row = csvRows && d.schema === "kairos::msg::VehicleState" ? csvRows.get(`${v.step}/${v.id}`) : undefined;
      if (row) {
        csvRows.delete(`${v.step}/${v.id}`);
        for (const [k, want] of Object.entries(row)) {
          const got = k === "t_s" ? [v.t_s] : Array.from(v[k]);
          want.forEach((w, i) => {
            if (!(Math.abs(got[i] - w) <= 1e-8 * Math.abs(w) + 1e-15))
              fail(`${key}: ${k}[${i}] = ${got[i]}, trajectory.csv step ${v.step} id ${v.id} has ${w}`);
          });
        }
      }
      continue;
    }
    const e = byKey.get(key);
    if (!d || !e) {
      fail(`unexpected message ${key}`);
      continue;
    }
    byKey.delete(key);
    if (m.logTime < lastLog) fail(`${key}: out of log-time order`);
    lastLog = m.logTime;
    if (d.schema !== e.schema) fail(`${key}: schema ${d.schema}, expected ${e.schema}`);
    if (m.logTime.toString() !== e.log_time) fail(`${key}: log time ${m.logTime}, expected ${e.log_time}`);
    if (m.publishTime.toString() !== e.publish_time) fail(`${key}: publish time ${m.publishTime}, expected ${e.publish_time}`);
    compare(key, d.reader.readMessage(m.data), e.value);
  }
  if (byKey) for (const key of byKey.keys()) fail(`missing message ${key}`);
  if (csvRows) for (const key of csvRows.keys()) fail(`trajectory.csv row step/id ${key} has no VehicleState in the file`);
  if (viz) vizCheck();
  if (statesSeen < minStates) fail(`${statesSeen} VehicleState messages, expected at least ${minStates}`);

  // The stream reader walks every record of the file, validating chunk CRCs.
  const stream = new core.McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let streamed = 0;
  let footer = false;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Message") ++streamed;
    if (r.type === "Footer") footer = true;
  }
  if (!stream.done() || !footer) fail("stream reader did not reach the footer and closing magic");
  if (BigInt(streamed) !== total) fail(`stream reader saw ${streamed} messages, expected ${total}`);

  if (failures.length > 0) {
    for (const f of failures.slice(0, 20)) console.error(`validate: ${file}: ${f}`);
    if (failures.length > 20) console.error(`validate: ... ${failures.length - 20} more`);
    process.exit(1);
  }
  console.log(`validate: ${file}: ${seen} messages on ${decoders.size} channels in ${reader.chunkIndexes.length} chunks ${expected ? "decode as expected" : csvPath ? "decode, states equal to trajectory.csv" : "decode"}`);
} catch (e) {
  console.error(`validate: ${file}: ${e.message}`);
  process.exit(1);
}
