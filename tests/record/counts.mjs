// node counts.mjs RUN_DIR [--mcap FILE] [--vehicles N]
// A recording against the sim's own count: RUN_DIR/run.mcap (or --mcap FILE),
// opened with @mcap/core's indexed reader (chunk CRCs validated), must hold,
// for every vehicle i of RUN_DIR/metrics.json, exactly as many messages on
// kairos/vehicle/<i>/state as the sim says it published to i
// (vehicles[i].states_published, re-sends included), each decoding to a
// VehicleState of vehicle i; at least one Command on
// kairos/vehicle/<i>/command, each of vehicle i; and vehicle i's Plan on
// kairos/plan. The sim must have published at least one state to every
// vehicle and 100 per vehicle on average (a run that did not fly cannot
// pass; a vehicle the sim declared lost early gets fewer).
// --vehicles N: metrics.json must list N vehicles.
// Exit 0 ok, 1 a check failed, 2 the tools or the files could not be used,
// 3 bad usage.
import { readFile } from "node:fs/promises";

let core, support, parser, serialization;
try {
  core = await import("@mcap/core");
  support = await import("@mcap/support");
  parser = await import("@foxglove/omgidl-parser");
  serialization = await import("@foxglove/omgidl-serialization");
} catch (e) {
  console.error(`counts: Foxglove npm packages missing (${e.code ?? e.message}): run scripts/setup-deps.sh`);
  process.exit(2);
}

const args = process.argv.slice(2);
const opt = (name) => {
  const i = args.indexOf(name);
  return i > 0 ? args[i + 1] : undefined;
};
const dir = args[0];
if (!dir || dir.startsWith("--")) {
  console.error("usage: node counts.mjs RUN_DIR [--mcap FILE] [--vehicles N]");
  process.exit(3);
}
const mcapPath = opt("--mcap") ?? `${dir}/run.mcap`;
const wantVehicles = opt("--vehicles") !== undefined ? Number(opt("--vehicles")) : undefined;
const kMinMeanStates = 100;

let bytes, metrics;
try {
  bytes = new Uint8Array(await readFile(mcapPath));
  metrics = JSON.parse(await readFile(`${dir}/metrics.json`, "utf8"));
} catch (e) {
  console.error(`counts: ${e.message}`);
  process.exit(2);
}

const failures = [];
const fail = (m) => failures.push(m);
const vehicles = metrics.vehicles ?? [];
if (wantVehicles !== undefined && vehicles.length !== wantVehicles)
  fail(`metrics.json lists ${vehicles.length} vehicles, expected ${wantVehicles}`);

const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const states = new Map(), commands = new Map(), plans = new Set();
const bump = (m, k) => m.set(k, (m.get(k) ?? 0) + 1);
try {
  const reader = await core.McapIndexedReader.Initialize({ readable, decompressHandlers: await support.loadDecompressHandlers() });
  const decoders = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    if (!schema || !["kairos::msg::VehicleState", "kairos::msg::Command", "kairos::msg::Plan"].includes(schema.name)) continue;
    const defs = parser.parseIDL(new TextDecoder().decode(schema.data));
    decoders.set(id, { topic: ch.topic, schema: schema.name, reader: new serialization.MessageReader(schema.name, defs) });
  }
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const d = decoders.get(m.channelId);
    if (!d) continue;
    const v = d.reader.readMessage(m.data);
    const topicId = /^kairos\/vehicle\/(\d+)\//.exec(d.topic)?.[1];
    if (d.schema === "kairos::msg::Plan") {
      plans.add(v.vehicle_id);
      continue;
    }
    if (topicId === undefined || Number(topicId) !== v.id) fail(`${d.topic}: a ${d.schema} of vehicle ${v.id}`);
    bump(d.schema === "kairos::msg::VehicleState" ? states : commands, v.id);
  }
} catch (e) {
  console.error(`counts: ${mcapPath}: ${e.message}`);
  process.exit(1);
}

let published = 0;
for (const v of vehicles) {
  const pub = v.states_published;
  if (typeof pub !== "number") {
    fail(`metrics.json vehicle ${v.id}: no states_published`);
    continue;
  }
  published += pub;
  const got = states.get(v.id) ?? 0;
  if (pub < 1) fail(`vehicle ${v.id}: the sim published no state to it`);
  if (got !== pub) fail(`vehicle ${v.id}: ${got} states recorded, the sim published ${pub} (${pub - got} missing)`);
  if (!(commands.get(v.id) > 0)) fail(`vehicle ${v.id}: no command recorded`);
  if (!plans.has(v.id)) fail(`vehicle ${v.id}: no plan recorded`);
}
if (vehicles.length === 0 || published < kMinMeanStates * vehicles.length)
  fail(`the sim published ${published} states to ${vehicles.length} vehicles (at least ${kMinMeanStates} each on average expected)`);
if (failures.length > 0) {
  for (const f of failures.slice(0, 20)) console.error(`counts: ${mcapPath}: ${f}`);
  if (failures.length > 20) console.error(`counts: ... ${failures.length - 20} more`);
  process.exit(1);
}
const nCmd = [...commands.values()].reduce((a, b) => a + b, 0);
console.log(`counts: ${mcapPath}: ${vehicles.length} vehicles, ${published} states recorded = published, ${nCmd} commands, ${plans.size} plans`);
