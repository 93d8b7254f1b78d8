// node replay_compare.mjs SOURCE.mcap CHECKER.mcap [--min-topics K]
// The check of `kairos replay`: SOURCE is the recording that was replayed,
// CHECKER what a passive kairos-record received from the replay. Read with
// @mcap/core's stream reader (CRCs validated), so the comparison does not
// rest on kairos's own MCAP reader. For every kairos topic (channels named
// kairos/...; the derived Foxglove /kairos/viz/... channels are left out)
// both files must hold the same messages in the same order: equal count and
// each payload byte for byte equal (CDR of the same sample), and the same
// set of kairos topics, at least K of them. Exit 0 same, 1 differ, 2 the
// tools or a file could not be used, 3 bad usage.
import { readFile } from "node:fs/promises";

let core, support;
try {
  core = await import("@mcap/core");
  support = await import("@mcap/support");
} catch (e) {
  console.error(`replay_compare: Foxglove npm packages missing (${e.code ?? e.message}): run scripts/setup-deps.sh`);
  process.exit(2);
}

const args = process.argv.slice(2);
const minAt = args.indexOf("--min-topics");
const minTopics = minAt >= 0 ? Number(args[minAt + 1]) : 1;
const files = args.filter((a, i) => a !== "--min-topics" && args[i - 1] !== "--min-topics");
if (files.length !== 2 || !Number.isInteger(minTopics)) {
  console.error("usage: node replay_compare.mjs SOURCE.mcap CHECKER.mcap [--min-topics K]");
  process.exit(3);
}

const decompressHandlers = await support.loadDecompressHandlers();

// topic -> [payload, ...] in file order, kairos topics only.
async function kairosTopics(path) {
  let bytes;
  try {
    bytes = await readFile(path);
  } catch (e) {
    console.error(`replay_compare: ${path}: ${e.message}`);
    process.exit(2);
  }
  const stream = new core.McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  const channels = new Map();
  const topics = new Map();
  let footer = false;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Channel") channels.set(r.id, r.topic);
    else if (r.type === "Footer") footer = true;
    else if (r.type === "Message") {
      const topic = channels.get(r.channelId);
      if (!topic.startsWith("kairos/")) continue;
      if (!topics.has(topic)) topics.set(topic, []);
      topics.get(topic).push(r.data);
    }
  }
  if (!stream.done() || !footer) {
    console.error(`replay_compare: ${path}: the stream reader did not reach the footer`);
    process.exit(1);
  }
  return topics;
}

const [src, got] = [await kairosTopics(files[0]), await kairosTopics(files[1])];
const failures = [];
for (const t of new Set([...src.keys(), ...got.keys()])) {
  const a = src.get(t) ?? [];
  const b = got.get(t) ?? [];
  if (a.length !== b.length) failures.push(`${t}: ${a.length} messages replayed, ${b.length} received`);
  const n = Math.min(a.length, b.length);
  for (let i = 0; i < n; ++i)
    if (Buffer.compare(Buffer.from(a[i]), Buffer.from(b[i])) !== 0) {
      failures.push(`${t}: message ${i} of ${n} differs (first difference; ${a[i].length} and ${b[i].length} bytes)`);
      break;
    }
}
if (src.size < minTopics) failures.push(`${files[0]} has ${src.size} kairos topics, expected at least ${minTopics}`);
if (failures.length > 0) {
  for (const f of failures.slice(0, 20)) console.error(`replay_compare: ${f}`);
  process.exit(1);
}
const total = [...src.values()].reduce((s, v) => s + v.length, 0);
const counts = [...src.entries()].map(([t, v]) => `${t} ${v.length}`).join(", ");
console.log(`replay_compare: the same ${total} samples on ${src.size} kairos topics, payloads byte-equal, in order (${counts})`);
