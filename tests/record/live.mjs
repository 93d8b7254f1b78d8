// node live.mjs --foxglove BIN --kairos BIN --scenario FILE --domain D --out DIR [--states N] [--dds V] [--secure DIR]
// The live view, checked with Foxglove's own client: starts kairos-foxglove
// (any free port) on domain D, checks that a second one on the same port
// exits 2 naming the port, connects a @foxglove/ws-protocol FoxgloveClient
// (on `ws`), starts a real-time `kairos run` of FILE on D, and checks:
// - serverInfo, then every kairos topic of the run advertised (plan, swarm,
//   status, each vehicle's state and command) with encoding cdr,
//   schemaEncoding omgidl, the schema name of its type and an IDL schema
//   @foxglove/omgidl-parser parses; the Foxglove 3-D and Plot channels too;
// - N states of vehicle 0 decoded by @foxglove/omgidl-serialization from
//   the advertised schema: id 0, step strictly increasing, t_s = step * dt,
//   finite, unit quaternion, log time a wall-clock time not going back;
// - N states of vehicle 0 and some of vehicle 1 (it may be lost early on a
//   loaded host) decoded likewise;
// - unsubscribe works: after both state channels are unsubscribed and
//   kairos/swarm subscribed (handled in that order by the server, and the
//   connection is ordered), no state follows the first swarm sample, which
//   counts the run's 2 vehicles;
// - a FrameTransforms message places vehicle_0 at a finite position;
// - every decoded state equals the measured state of its step in the run's
//   trajectory.csv (printed with %.9g, so to 1e-8 relative);
// - SIGINT stops kairos-foxglove with exit 130, closing the connection.
// Exit 0 ok, 1 a check failed, 2 a tool or process could not be used, 3 usage.
import { spawn } from "node:child_process";
import { existsSync, readFileSync, mkdirSync, rmSync } from "node:fs";
import path from "node:path";

let FoxgloveClient, WebSocket, parser, serialization;
try {
  ({ FoxgloveClient } = (await import("@foxglove/ws-protocol")).default);
  WebSocket = (await import("ws")).default;
  parser = await import("@foxglove/omgidl-parser");
  serialization = await import("@foxglove/omgidl-serialization");
} catch (e) {
  console.error(`live: Foxglove npm packages missing (${e.code ?? e.message}): run scripts/setup-deps.sh`);
  process.exit(2);
}

const opt = { states: "500", dds: "cyclone" };
for (let i = 2; i < process.argv.length; i += 2) opt[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
for (const k of ["foxglove", "kairos", "scenario", "domain", "out"]) {
  if (!opt[k]) {
    console.error("usage: node live.mjs --foxglove BIN --kairos BIN --scenario FILE --domain D --out DIR [--states N] [--dds V] [--secure DIR]");
    process.exit(3);
  }
}
const wantStates = Number(opt.states);
const secure = opt.secure ? ["--secure", opt.secure] : [];  // DDS Security for the run and the bridge

const failures = [];
const fail = (m) => failures.push(m);
class Fatal extends Error {}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
// Resolves once pred() holds; throws Fatal naming `what` after timeoutMs.
async function until(pred, timeoutMs, what) {
  const end = Date.now() + timeoutMs;
  while (!pred()) {
    if (Date.now() > end) throw new Fatal(`timed out after ${timeoutMs / 1000} s waiting for ${what}`);
    await sleep(20);
  }
}

function start(bin, args, capture = false) {
  const p = spawn(bin, args, { stdio: ["ignore", "inherit", capture ? "pipe" : "inherit"] });
  const c = { p, code: undefined, signal: undefined, stderr: "" };
  if (capture) p.stderr.on("data", (d) => (c.stderr += d));
  p.on("exit", (code, signal) => Object.assign(c, { code, signal }));
  p.on("error", (e) => Object.assign(c, { code: -1, stderr: c.stderr + e.message }));
  return c;
}
const exited = (c) => c.code !== undefined || c.signal !== undefined;

const kairosTypes = new Map([
  ["kairos/plan", "kairos::msg::Plan"],
  ["kairos/swarm", "kairos::msg::SwarmState"],
  ["kairos/status", "kairos::msg::AgentStatus"],
]);
const vehicles = 2;  // scenarios/catch.yaml
for (let i = 0; i < vehicles; ++i) {
  kairosTypes.set(`kairos/vehicle/${i}/state`, "kairos::msg::VehicleState");
  kairosTypes.set(`kairos/vehicle/${i}/command`, "kairos::msg::Command");
}
const vizTypes = new Map([
  ["/kairos/viz/tf", "foxglove::FrameTransforms"],
  ["/kairos/viz/scene", "foxglove::SceneUpdate"],
  ...Array.from({ length: vehicles }, (_, i) => [`/kairos/viz/vehicle/${i}`, "kairos::viz::VehiclePlot"]),
]);

rmSync(opt.out, { recursive: true, force: true });
mkdirSync(opt.out, { recursive: true });
const portFile = path.join(opt.out, "foxglove.port");
const children = [];
let client;

try {
  // The bridge, on a free port.
  const fox = start(opt.foxglove, ["--domain", opt.domain, "--dds", opt.dds, ...secure, "--port", "0", "--ready-file", portFile]);
  children.push(fox);
  await until(() => existsSync(portFile) && readFileSync(portFile, "utf8").trim() !== "" || exited(fox), 20000, "kairos-foxglove to listen");
  if (exited(fox)) throw new Fatal(`kairos-foxglove exited (${fox.code ?? fox.signal}) before listening`);
  const port = readFileSync(portFile, "utf8").trim();

  // A second one on the same port: exit 2, one line naming the port and the fix.
  const dup = start(opt.foxglove, ["--domain", opt.domain, "--dds", opt.dds, "--port", port], true);
  children.push(dup);
  await until(() => exited(dup), 20000, "the second kairos-foxglove to give up on the port in use");
  const dupErr = dup.stderr.trim().split("\n").pop() ?? "";
  if (dup.code !== 2 || !dupErr.includes(`port ${port}`) || !dupErr.includes("--port"))
    fail(`kairos-foxglove on a port in use: exit ${dup.code}, last line "${dupErr}" (want exit 2 naming port ${port} and --port)`);

  // The client.
  client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  let serverInfo, closed = false, clientError;
  const channels = new Map();  // topic -> { channel, reader }
  const statuses = [];
  client.on("serverInfo", (i) => (serverInfo = i));
  client.on("status", (s) => statuses.push(s));
  client.on("error", (e) => (clientError = e));
  client.on("close", () => (closed = true));
  client.on("advertise", (list) => {
    for (const ch of list) {
      if (channels.has(ch.topic)) fail(`${ch.topic} advertised twice`);
      const want = kairosTypes.get(ch.topic) ?? vizTypes.get(ch.topic) ??
                   (/^\/kairos\/viz\/vehicle\/[0-9]+$/.test(ch.topic) ? "kairos::viz::VehiclePlot" : undefined);
      if (!want) {
        fail(`unexpected channel ${ch.topic}`);
        continue;
      }
      if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl" || ch.schemaName !== want) {
        fail(`${ch.topic}: encoding ${ch.encoding}, schemaEncoding ${ch.schemaEncoding}, schemaName ${ch.schemaName} ` +
             `(want cdr, omgidl, ${want})`);
        continue;
      }
      try {
        channels.set(ch.topic, { channel: ch, reader: new serialization.MessageReader(want, parser.parseIDL(ch.schema)) });
      } catch (e) {
        fail(`${ch.topic}: schema ${want} does not parse or has no such type: ${e.message}`);
      }
    }
  });
  await until(() => serverInfo || closed, 20000, "serverInfo");
  if (!serverInfo) throw new Fatal(`connection closed before serverInfo (${clientError?.message ?? "no error"})`);
  if (serverInfo.name !== "kairos-foxglove") fail(`serverInfo.name ${serverInfo.name}`);

  // Subscriptions: id -> handler.
  const handlers = new Map();
  client.on("message", (m) => handlers.get(m.subscriptionId)?.(m));
  const decode = (topic, m) => channels.get(topic).reader.readMessage(new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength));
  const subscribe = (topic, fn) => {
    const id = client.subscribe(channels.get(topic).channel.id);
    handlers.set(id, (m) => fn(decode(topic, m), m));
    return id;
  };

  // The run.
  const runDir = path.join(opt.out, "run");
  const run = start(opt.kairos, ["run", opt.scenario, "--mode", "realtime", "--no-plot", "--dds", opt.dds, ...secure, "--domain", opt.domain, "--out", runDir]);
  children.push(run);

  const states = new Map([[0, []], [1, []]]);  // vehicle -> decoded states
  let lastLog = 0n;
  const onState = (v, m) => {
    states.get(v.id)?.push(v);
    const nowNs = BigInt(Date.now()) * 1000000n;
    if (m.timestamp < nowNs - 60_000_000_000n || m.timestamp > nowNs + 1_000_000_000n)
      fail(`state ${v.id}/${v.step}: log time ${m.timestamp} ns is not a wall-clock time of now (${nowNs})`);
    if (m.timestamp < lastLog) fail(`state ${v.id}/${v.step}: log time went back`);
    lastLog = m.timestamp;
  };
  await until(() => ["0", "1"].every((i) => channels.has(`kairos/vehicle/${i}/state`)) || exited(run), 60000,
              "the state channels advertised");
  if (!channels.has("kairos/vehicle/0/state")) throw new Fatal(`the run exited (${run.code ?? run.signal}) before vehicle 0 flew`);
  const stateSubs = ["0", "1"].filter((i) => channels.has(`kairos/vehicle/${i}/state`))
                              .map((i) => subscribe(`kairos/vehicle/${i}/state`, onState));
  let tf;
  await until(() => channels.has("/kairos/viz/tf"), 10000, "/kairos/viz/tf advertised");
  const subTf = subscribe("/kairos/viz/tf", (v) => {
    if (v.transforms.some((t) => t.child_frame_id === "vehicle_0")) tf = v;
  });
  await until(() => states.get(0).length >= wantStates || exited(run), 60000, `${wantStates} states of vehicle 0`);
  if (states.get(0).length < wantStates) fail(`${states.get(0).length} states of vehicle 0 decoded (want ${wantStates})`);
  if (states.get(1).length === 0) fail("no state of vehicle 1 decoded");

  // Unsubscribe the states, subscribe the swarm: no state after its first sample.
  for (const id of stateSubs) client.unsubscribe(id);  // handlers kept, so a late state is seen
  const statesBefore = () => states.get(0).length + states.get(1).length;
  let atSwarm, swarm;
  subscribe("kairos/swarm", (v) => {
    if (atSwarm === undefined) [atSwarm, swarm] = [statesBefore(), v];
  });
  await until(() => atSwarm !== undefined, 10000, "a kairos/swarm sample");
  await until(() => channels.has("kairos/status") || exited(run), 30000, "kairos/status advertised");
  if (statesBefore() !== atSwarm) fail(`${statesBefore() - atSwarm} states arrived after the unsubscribe took effect`);
  if (swarm.n_total !== vehicles) fail(`kairos/swarm: n_total ${swarm.n_total} (want ${vehicles})`);
  // FoxgloveView holds frames back while a known vehicle has no state yet (up to 0.5 s of sim time).
  await until(() => tf || exited(run), 30000, "a FrameTransforms with vehicle_0");
  client.unsubscribe(subTf);
  if (!tf) fail("no FrameTransforms with vehicle_0 arrived");
  else {
    const t = tf.transforms.find((x) => x.child_frame_id === "vehicle_0");
    if (t.parent_frame_id !== "world" || ![t.translation.x, t.translation.y, t.translation.z].every(Number.isFinite))
      fail(`FrameTransforms world -> vehicle_0: ${JSON.stringify(t)}`);
  }

  // The run ends; every kairos topic was advertised.
  await until(() => exited(run), 90000, "the run to finish");
  if (run.code !== 0 && run.code !== 1) throw new Fatal(`kairos run failed (exit ${run.code ?? run.signal})`);
  for (const t of [...kairosTypes.keys(), ...vizTypes.keys()]) if (!channels.has(t)) fail(`${t} not advertised`);

  // Sane values, and equal to the sim's measured states.
  const csv = readFileSync(path.join(runDir, "trajectory.csv"), "utf8").trim().split("\n");
  const head = csv[0].split(",");
  const col = (n) => {
    const i = head.indexOf(n);
    if (i < 0) throw new Fatal(`trajectory.csv: no column ${n}`);
    return i;
  };
  const cols = {
    t_s: [col("t_s")],
    p_w: ["pm_x", "pm_y", "pm_z"].map(col),
    v_w: ["vm_x", "vm_y", "vm_z"].map(col),
    q_wb: ["qm_w", "qm_x", "qm_y", "qm_z"].map(col),
    omega_b: ["wm_x", "wm_y", "wm_z"].map(col),
  };
  const rows = new Map(csv.slice(1).map((l) => {
    const f = l.split(",");
    return [`${f[col("id")]}/${f[col("step")]}`, f];
  }));
  let compared = 0;
  for (const [id, list] of states) {
    let prevStep = -1n;
    let dt;
    for (const v of list) {
      const tag = `state ${id}/${v.step}`;
      if (v.id !== id) fail(`${tag}: id ${v.id} on vehicle ${id}'s channel`);
      if (v.step <= prevStep) fail(`${tag}: step not increasing (after ${prevStep})`);
      prevStep = v.step;
      const nums = [v.t_s, ...v.p_w, ...v.v_w, ...v.q_wb, ...v.omega_b];
      if (!nums.every(Number.isFinite)) fail(`${tag}: not finite: ${nums}`);
      if (Math.abs(Math.hypot(...v.q_wb) - 1) > 1e-6) fail(`${tag}: |q_wb| = ${Math.hypot(...v.q_wb)}`);
      if (v.step > 0n) {
        dt ??= v.t_s / Number(v.step);
        if (Math.abs(v.t_s - Number(v.step) * dt) > 1e-9 * Math.max(1, v.t_s)) fail(`${tag}: t_s ${v.t_s} is not step * ${dt}`);
      }
      const f = rows.get(`${id}/${v.step}`);
      if (!f) {
        fail(`${tag}: no row in trajectory.csv`);
        continue;
      }
      ++compared;
      for (const [k, idx] of Object.entries(cols)) {
        const got = k === "t_s" ? [v.t_s] : Array.from(v[k]);
        idx.forEach((ci, j) => {
          const w = Number(f[ci]);
          if (!(Math.abs(got[j] - w) <= 1e-8 * Math.abs(w) + 1e-15)) fail(`${tag}: ${k}[${j}] = ${got[j]}, trajectory.csv has ${w}`);
        });
      }
    }
  }

  // The bridge's CPU time so far (utime + stime, /proc/PID/stat fields 14-15, at 100 ticks/s).
  const stat = readFileSync(`/proc/${fox.p.pid}/stat`, "utf8").split(") ")[1].split(" ");
  const foxCpu = (Number(stat[11]) + Number(stat[12])) / 100;

  // SIGINT: exit 130, the connection closed by the server.
  fox.p.kill("SIGINT");
  await until(() => exited(fox), 10000, "kairos-foxglove to stop on SIGINT");
  if (fox.code !== 130) fail(`kairos-foxglove exit ${fox.code ?? fox.signal} on SIGINT (want 130)`);
  await until(() => closed, 5000, "the connection to close");
  for (const s of statuses) fail(`status from the server: ${JSON.stringify(s)}`);

  console.log(`live: ${channels.size} channels advertised; ${states.get(0).length} states of vehicle 0 and ` +
              `${states.get(1).length} of vehicle 1 decoded (vehicle 0 steps ${states.get(0)[0]?.step}..${states.get(0).at(-1)?.step}), ` +
              `${compared} equal to trajectory.csv; run exit ${run.code}; kairos-foxglove used ${foxCpu.toFixed(2)} s of CPU`);
} catch (e) {
  if (!(e instanceof Fatal)) throw e;
  console.error(`live: ${e.message}`);
  for (const c of children) if (!exited(c)) c.p.kill("SIGTERM");
  process.exit(2);
} finally {
  client?.close();
  for (const c of children) if (!exited(c)) c.p.kill("SIGTERM");
}

if (failures.length) {
  for (const f of failures.slice(0, 30)) console.error(`live: FAIL ${f}`);
  if (failures.length > 30) console.error(`live: ... ${failures.length - 30} more`);
  process.exit(1);
}
console.log("live: ok");
