// foxglove_bridge against Foxglove's own client library (@foxglove/ws-protocol, under Node with
// the `ws` WebSocket) and decoders (@foxglove/ros2idl-parser + @foxglove/rosmsg2-serialization):
// channels with schemas, /chatter and a 256 KiB topic decoded, a service call, parameters got
// and set (and a refused value), client publishing (allowed, malformed, refused), and a
// stalled client that must not slow another client down.
//   node foxglove_client_test.mjs ws://127.0.0.1:PORT
// Needs FOXGLOVE_NODE_MODULES (npm_setup.sh's node_modules) and FOXGLOVE_HARC (the harc binary). Prints "ok"/"FAIL"/"note" lines,
// "foxglove client: OK" and exit 0 when every check passed.
import { createRequire } from "node:module";
import { execFile } from "node:child_process";

const require = createRequire(process.env.FOXGLOVE_NODE_MODULES + "/");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { parseRos2idl } = require("@foxglove/ros2idl-parser");
const { parse: parseRos2msg } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");

const url = process.argv[2];
const problems = [];
const check = (ok, what) => {
  console.log((ok ? "ok   " : "FAIL ") + what);
  if (!ok) problems.push(what);
  return ok;
};
const note = (what) => console.log("note " + what);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function until(pred, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (pred()) return true;
    await sleep(20);
  }
  return pred();
}

function connect() {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const s = { ws, client, info: null, channels: new Map(), services: new Map(), statuses: [],
              messages: new Map(), params: [], responses: [], failures: [] };
  client.on("serverInfo", (i) => (s.info = i));
  client.on("advertise", (cs) => cs.forEach((c) => s.channels.set(c.id, c)));
  client.on("unadvertise", (ids) => ids.forEach((id) => s.channels.delete(id)));
  client.on("advertiseServices", (ss) => ss.forEach((x) => s.services.set(x.id, x)));
  client.on("status", (x) => s.statuses.push(x));
  client.on("message", (m) => {
    if (!s.messages.has(m.subscriptionId)) s.messages.set(m.subscriptionId, []);
    const bytes = new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength).slice();
    s.messages.get(m.subscriptionId).push({ timestamp: m.timestamp, data: bytes });
  });
  client.on("parameterValues", (p) => s.params.push(p));
  client.on("serviceCallResponse", (r) => s.responses.push(r));
  client.on("serviceCallFailure", (f) => s.failures.push(f));
  client.on("error", (e) => note("client error: " + e));
  return s;
}
const channel = (s, topic) => [...s.channels.values()].find((c) => c.topic === topic);
const service = (s, name) => [...s.services.values()].find((x) => x.name === name);
const count = (s, sub) => (s.messages.get(sub) || []).length;

// Foxglove's decoder chain, as Foxglove and Lichtblick run it on a ros2msg or ros2idl channel.
function decoderFor(schema, encoding = "ros2idl") {
  try {
    const defs = encoding === "ros2msg" ? parseRos2msg(schema, { ros2: true }) : parseRos2idl(schema);
    return { reader: new MessageReader(defs), writer: new MessageWriter(defs) };
  } catch (e) {
    return { error: String(e.message || e).split("\n")[0] };
  }
}
const view = (b) => new DataView(b.buffer, b.byteOffset, b.byteLength);
const cdrString = (b, at) => {
  const n = view(b).getUint32(at, true);
  return new TextDecoder().decode(b.subarray(at + 4, at + 4 + n - 1));
};

// --time: a bridge under simulated time sends /clock as time messages, and says so.
if (process.argv[3] === "--time") {
  const t = connect();
  const times = [];
  t.client.on("time", (x) => times.push(x.timestamp));
  check(await until(() => t.info !== null, 5000), "serverInfo received (simulated time)");
  check(t.info && t.info.capabilities.includes("time"), "capability 'time' under simulated time");
  check(await until(() => times.length >= 2, 8000) && times[0] === 42000000005n,
        `time messages carry /clock (${times.length} received, first ${times[0]} ns)`);
  t.client.close();
  if (problems.length) process.exit(1);
  console.log("foxglove client: OK");
  process.exit(0);
}

const a = connect();
check(await until(() => a.info !== null, 5000), "serverInfo received");
const caps = a.info ? a.info.capabilities : [];
check(["parameters", "services", "clientPublish"].every((c) => caps.includes(c)),
      "capabilities: " + caps.join(", "));
check(await until(() => channel(a, "/chatter") && channel(a, "/blob") &&
                        service(a, "/can_bridge/enable"), 10000),
      "channels /chatter and /blob and service /can_bridge/enable advertised");

// 1. Every channel carries a schema, as the bags do, and Foxglove's parser accepts every one.
const channels = [...a.channels.values()];
check(channels.every((c) => c.encoding === "cdr" && c.schema.length > 0 &&
                            ["ros2msg", "ros2idl"].includes(c.schemaEncoding) &&
                            c.schemaName.includes("/msg/")),
      `${channels.length} channels, each with encoding cdr and a ros2msg or ros2idl schema`);
const unparsed = channels.filter((c) => decoderFor(c.schema, c.schemaEncoding).error);
check(unparsed.length === 0,
      unparsed.length ? `${unparsed.length}/${channels.length} schemas do not parse, e.g. ` +
                        `${unparsed[0].schemaName}: ` +
                        decoderFor(unparsed[0].schema, unparsed[0].schemaEncoding).error
                      : `all ${channels.length} schemas parse with Foxglove's parsers`);

// 2. /chatter: decoded with Foxglove's decoder where its schema parses, else from the CDR.
const chatter = channel(a, "/chatter");
const chatterSub = a.client.subscribe(chatter.id);
check(await until(() => count(a, chatterSub) >= 3, 5000), "/chatter messages received");
const chatterDecoder = decoderFor(chatter.schema, chatter.schemaEncoding);
const first = (a.messages.get(chatterSub) || [])[0];
check(chatterDecoder.reader !== undefined, "/chatter schema gives a MessageReader");
if (first && chatterDecoder.reader) {
  const text = chatterDecoder.reader.readMessage(first.data).data;
  check(/^Hello World: \d+$/.test(text), `/chatter decoded (rosmsg2-serialization): '${text}'`);
  check(first.timestamp > 0n, "messageData carries a receive timestamp");
}

// 3. A 256 KiB topic (harc_msgs/BenchPayload {uint64 seq; int64 sent_ns; sequence<uint8> data}).
const blob = channel(a, "/blob");
const blobSub = a.client.subscribe(blob.id);
check(await until(() => count(a, blobSub) >= 2, 5000), "/blob messages received");
for (const m of (a.messages.get(blobSub) || []).slice(0, 2)) {
  const blobDecoder = decoderFor(blob.schema, blob.schemaEncoding);
  const n = blobDecoder.reader ? blobDecoder.reader.readMessage(m.data).data.length : -1;
  check(n >= 262144 && m.data.length >= 24 + 262144,
        `/blob message of ${m.data.length} bytes holds ${n} data bytes`);
}

// 4. Service call: std_srvs/Trigger on /can_bridge/enable.
const enable = service(a, "/can_bridge/enable");
const requestDecoder = decoderFor(enable.request ? enable.request.schema : enable.requestSchema);
const request = requestDecoder.writer
  ? requestDecoder.writer.writeMessage({ structure_needs_at_least_one_member: 0 })
  : new Uint8Array([0, 1, 0, 0, 0]);
a.client.sendServiceCallRequest({ serviceId: enable.id, callId: 7, encoding: "cdr", data: request });
check(await until(() => a.responses.length + a.failures.length > 0, 10000), "service call answered");
if (a.responses.length) {
  const r = a.responses[0];
  const bytes = new Uint8Array(r.data.buffer, r.data.byteOffset, r.data.byteLength);
  const success = bytes[4] !== 0;
  const message = cdrString(bytes, 8);
  check(r.callId === 7 && r.serviceId === enable.id && r.encoding === "cdr",
        `/can_bridge/enable replied: success=${success} message='${message}'`);
} else if (a.failures.length) {
  check(false, "service call failed: " + a.failures[0].message);
}

// 5. Parameters: get, set, a refused value, and all of them.
const torque = "/walker_can_sim.hand_torque_right";
a.client.getParameters([torque], "g1");
await until(() => a.params.some((p) => p.id === "g1"), 8000);
const g1 = a.params.find((p) => p.id === "g1");
check(g1 && g1.parameters.length === 1 && g1.parameters[0].value === 0, `get ${torque} = 0`);
a.client.setParameters([{ name: torque, value: 1.5 }], "s1");
await until(() => a.params.some((p) => p.id === "s1"), 8000);
const s1 = a.params.find((p) => p.id === "s1");
check(s1 && s1.parameters[0] && s1.parameters[0].value === 1.5, `set ${torque} = 1.5 took effect`);
const statusesBefore = a.statuses.length;
a.client.setParameters([{ name: torque, value: 9 }], "s2");
await until(() => a.params.some((p) => p.id === "s2"), 8000);
const s2 = a.params.find((p) => p.id === "s2");
check(s2 && s2.parameters[0] && s2.parameters[0].value === 1.5 &&
      a.statuses.slice(statusesBefore).some((x) => x.level === 2 && /range|rejected/.test(x.message)),
      `set ${torque} = 9 (outside [-5, 5]) refused with a status error, value kept`);
a.client.getParameters([], "all");
await until(() => a.params.some((p) => p.id === "all"), 15000);
const all = a.params.find((p) => p.id === "all");
check(all && all.parameters.some((p) => p.name === "/demo_talker.rate_hz" && p.value === 100),
      `getParameters [] lists every node's parameters (${all ? all.parameters.length : 0})`);

// 6. Client publishing: allowed topic, malformed data, and a topic outside the allow-list.
const pubId = a.client.advertise({ topic: "/foxglove_test/chatter", encoding: "cdr",
                                   schemaName: "std_msgs/msg/String" });
const text = "from foxglove";
const cdr = new Uint8Array(4 + 4 + text.length + 1);
cdr.set([0, 1, 0, 0]);
view(cdr).setUint32(4, text.length + 1, true);
cdr.set(new TextEncoder().encode(text), 8);
a.client.sendMessage(pubId, cdr);
check(await until(() => channel(a, "/foxglove_test/chatter"), 5000),
      "a client-published topic appears as a channel");
const echoSub = a.client.subscribe(channel(a, "/foxglove_test/chatter").id);
await sleep(500);
for (let i = 0; i < 5; ++i) { a.client.sendMessage(pubId, cdr); await sleep(50); }
check(await until(() => count(a, echoSub) >= 1, 5000) &&
      cdrString(a.messages.get(echoSub)[0].data, 4) === text,
      "client-published message written to DDS and read back");
const before = a.statuses.length;
a.client.sendMessage(pubId, new Uint8Array([0, 1, 0, 0, 0xff, 0xff]));
a.client.advertise({ topic: "/walker/wheels/torque_cmd", encoding: "cdr",
                     schemaName: "harc_msgs/msg/SteeringTorque" });
await until(() => a.statuses.length >= before + 2, 3000);
const later = a.statuses.slice(before).map((x) => x.message);
check(later.some((m) => /rejected/.test(m)), "malformed client message rejected: " + later[0]);
check(later.some((m) => /client_topic_whitelist/.test(m)),
      "publishing on /walker/wheels/torque_cmd refused (not in client_topic_whitelist)");

// 7. A stalled client: subscribes to everything large and stops reading. The other client's
// /chatter rate must not change.
const rateOver = async (ms) => {
  const n0 = count(a, chatterSub);
  await sleep(ms);
  return ((count(a, chatterSub) - n0) * 1000) / ms;
};
// The publisher's own rate, as `harc topic hz` measures it on DDS (FOXGLOVE_HARC: the binary).
const publisherHz = (seconds) => new Promise((resolve) => {
  execFile(process.env.FOXGLOVE_HARC, ["topic", "hz", "/chatter", "--duration", String(seconds)],
           (err, out) => {
             const m = /average rate: ([0-9.]+) Hz/.exec(out || "");
             resolve(m ? Number(m[1]) : 0);
           });
});
const [before_hz, pub_before_hz] = await Promise.all([rateOver(3000), publisherHz(3)]);
const b = connect();
await until(() => channel(b, "/blob") && channel(b, "/chatter"), 5000);
b.client.subscribe(channel(b, "/blob").id);
b.client.subscribe(channel(b, "/chatter").id);
await sleep(300);
b.ws._socket.pause();  // never reads again: the kernel buffers fill, then the bridge's queue
await sleep(3000);
const [during_hz, pub_during_hz] = await Promise.all([rateOver(3000), publisherHz(3)]);
check(pub_during_hz >= 0.9 * pub_before_hz && pub_before_hz > 50,
      `publisher's /chatter rate on DDS with a stalled client: ${pub_during_hz.toFixed(1)} Hz ` +
      `(before: ${pub_before_hz.toFixed(1)} Hz)`);
check(during_hz >= 0.9 * before_hz && before_hz > 50,
      `other client's /chatter rate with a stalled client: ${during_hz.toFixed(1)} Hz ` +
      `(before: ${before_hz.toFixed(1)} Hz)`);
console.log(`stalled client: received ${[...b.messages.values()].reduce((n, v) => n + v.length, 0)} messages before stalling`);

b.ws._socket.destroy();
a.client.close();
if (problems.length) {
  console.log(`foxglove client: ${problems.length} check(s) failed`);
  process.exit(1);
}
console.log("foxglove client: OK");
process.exit(0);
