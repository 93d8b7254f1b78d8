// node layout.mjs LAYOUT.json FILE.mcap
// docs/foxglove-layout.json names what a kairos recording has: it parses as
// a Foxglove layout (configById, layout tree naming only configured panels),
// its 3-D panel shows topics of FILE.mcap with the Foxglove schema it expects,
// and each Plot series path "<topic>.<field>" names a channel of FILE.mcap
// whose schema (parsed by @foxglove/omgidl-parser) has that numeric field.
// Exit 0 ok, 1 a check failed, 2 the tools or files could not be used.
import { readFile } from "node:fs/promises";

let core, support, parser;
try {
  core = await import("@mcap/core");
  support = await import("@mcap/support");
  parser = await import("@foxglove/omgidl-parser");
} catch (e) {
  console.error(`layout: Foxglove npm packages missing (${e.code ?? e.message}): run scripts/setup-deps.sh`);
  process.exit(2);
}
const [layoutPath, file] = process.argv.slice(2);
let layout, bytes;
try {
  layout = JSON.parse(await readFile(layoutPath, "utf8"));
  bytes = new Uint8Array(await readFile(file));
} catch (e) {
  console.error(`layout: ${e.message}`);
  process.exit(2);
}
const failures = [];
const readable = { size: async () => BigInt(bytes.byteLength), read: async (o, l) => bytes.subarray(Number(o), Number(o + l)) };
const reader = await core.McapIndexedReader.Initialize({ readable, decompressHandlers: await support.loadDecompressHandlers() });
const channels = new Map();
for (const ch of reader.channelsById.values()) {
  const schema = reader.schemasById.get(ch.schemaId);
  channels.set(ch.topic, { name: schema.name, defs: parser.parseIDL(new TextDecoder().decode(schema.data)) });
}

const panels = layout.configById ?? {};
const used = [];
(function walk(node) {
  if (typeof node === "string") used.push(node);
  else if (node && typeof node === "object") {
    walk(node.first);
    walk(node.second);
  } else failures.push(`layout tree: unexpected ${JSON.stringify(node)}`);
})(layout.layout);
for (const id of used) if (!panels[id]) failures.push(`layout names panel ${id}, which has no config`);

const want3d = { "/kairos/viz/scene": "foxglove::SceneUpdate", "/kairos/viz/tf": "foxglove::FrameTransforms" };
let plots = 0;
for (const [id, cfg] of Object.entries(panels)) {
  if (id.startsWith("3D!")) {
    if (cfg.followTf !== "world") failures.push(`${id}: followTf ${cfg.followTf}, expected world`);
    for (const topic of Object.keys(cfg.topics ?? {})) {
      const ch = channels.get(topic);
      if (!ch || ch.name !== want3d[topic]) failures.push(`${id}: topic ${topic} is not a ${want3d[topic] ?? "known"} channel of ${file}`);
    }
  } else if (id.startsWith("Plot!")) {
    for (const p of cfg.paths ?? []) {
      ++plots;
      const m = /^(\/[A-Za-z0-9_/]+)\.([A-Za-z0-9_]+)$/.exec(p.value);
      const ch = m && channels.get(m[1]);
      const def = ch && ch.defs.find((d) => d.name === ch.name);
      const field = def && def.definitions.find((f) => f.name === m[2]);
      if (!field || !["float64", "double", "uint32", "int32"].includes(field.type))
        failures.push(`${id}: series ${p.value} is no numeric field of a channel of ${file}`);
    }
  } else failures.push(`panel ${id}: not a 3D or Plot panel`);
}
if (plots === 0) failures.push("no Plot series");
if (failures.length) {
  for (const f of failures) console.error(`layout: ${layoutPath}: ${f}`);
  process.exit(1);
}
console.log(`layout: ${layoutPath}: ${used.length} panels, ${plots} plot series, all on channels of ${file}`);
