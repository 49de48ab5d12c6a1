// The generated harc_msgs package and the registry's schemas, checked with Foxglove's own
// decoder chain (npm, not ours):
//  1. every msg/*.msg and srv/*.srv of the package equals the registry's .msg text of its type
//     (srv: request, "---", response), and parses with @foxglove/rosmsg;
//  2. for EVERY idl/ type (one line of harc_msgs_cdr_samples each): the ros2msg schema parses
//     (@foxglove/rosmsg), @foxglove/rosmsg2-serialization's MessageWriter serialises the sample
//     value to exactly the bytes harc's fastddsgen writer produced, and MessageReader decodes
//     harc's bytes back to the value — from the ros2msg schema and from the ros2idl schema
//     (@foxglove/ros2idl-parser).
//   node ros2_msgs_crosscheck.mjs PACKAGE_DIR SAMPLES.jsonl
// Prints "ros2_msgs cross-check: OK ..." and exits 0, or lists every problem and exits 1.
import { createRequire } from "node:module";
import { readFileSync, readdirSync } from "node:fs";

const require = createRequire(process.env.MCAP_NODE_MODULES + "/");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");
const { parseRos2idl } = require("@foxglove/ros2idl-parser");

const [pkgDir, samplesFile] = process.argv.slice(2);
const problems = [];
const samples = readFileSync(samplesFile, "utf8").trim().split("\n").map((l) => JSON.parse(l));
const byType = new Map(samples.map((s) => [s.type, s]));
const ownText = (schema) => schema.split("\n" + "=".repeat(80) + "\n")[0];

// JSON carries 64-bit integers as strings; MessageWriter wants BigInt. Walks the definition.
function toWire(value, typeName, defs) {
  const def = defs.find((d) => d.name === typeName);  // the root has no name
  const out = {};
  for (const f of def.definitions) {
    if (f.isConstant) continue;
    const one = (v) =>
      f.isComplex ? toWire(v, f.type, defs)
      : f.type === "int64" || f.type === "uint64" ? BigInt(v)
      : v;
    out[f.name] = f.isArray ? value[f.name].map(one) : one(value[f.name]);
  }
  return out;
}

// Decoded values hold BigInt and typed arrays, the ros2idl chain names Time's nanoseconds
// "nsec" and keeps ROS 2's placeholder member of empty structures (rosidl's .idl has it, the
// .msg has not): normalise both sides to plain JSON before comparing.
function plain(v) {
  if (typeof v === "bigint") return v.toString();
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") {
    const o = {};
    for (const [k, x] of Object.entries(v)) {
      if (k !== "structure_needs_at_least_one_member") o[k === "nsec" ? "nanosec" : k] = plain(x);
    }
    return o;
  }
  return v;
}
// The samples' float32 values are exact in binary32, so decoded values compare exactly.
const same = (a, b) => JSON.stringify(plain(a)) === JSON.stringify(plain(b));
const hex = (u8) => Buffer.from(u8).toString("hex");

// 1. The package files.
let msgFiles = 0, srvFiles = 0;
for (const f of readdirSync(`${pkgDir}/msg`)) {
  const name = `harc_msgs/msg/${f.replace(/\.msg$/, "")}`;
  const text = readFileSync(`${pkgDir}/msg/${f}`, "utf8");
  const s = byType.get(name);
  ++msgFiles;
  if (!s) { problems.push(`${f}: no sample of ${name}`); continue; }
  if (text !== ownText(s.ros2msg)) problems.push(`${f}: differs from the registry's .msg text of ${name}`);
  try { parse(s.ros2msg.replace(ownText(s.ros2msg), text), { ros2: true }); }
  catch (e) { problems.push(`${f}: @foxglove/rosmsg: ${e.message}`); }
}
for (const f of readdirSync(`${pkgDir}/srv`)) {
  const base = `harc_msgs/srv/${f.replace(/\.srv$/, "")}`;
  const text = readFileSync(`${pkgDir}/srv/${f}`, "utf8");
  const req = byType.get(`${base}_Request`), res = byType.get(`${base}_Response`);
  ++srvFiles;
  if (!req || !res) { problems.push(`${f}: no samples of ${base}_Request/_Response`); continue; }
  const [reqText, resText, ...rest] = text.split(/^---\n/m);
  if (rest.length || reqText !== ownText(req.ros2msg) || resText !== ownText(res.ros2msg))
    problems.push(`${f}: request/response differ from the registry's .msg texts`);
  for (const [part, s] of [[reqText, req], [resText, res]]) {
    try { parse(s.ros2msg.replace(ownText(s.ros2msg), part ?? ""), { ros2: true }); }
    catch (e) { problems.push(`${f}: @foxglove/rosmsg: ${e.message}`); }
  }
}
const ownTypes = samples.filter((s) => s.type.startsWith("harc_msgs/msg/")).length;
if (msgFiles !== ownTypes) problems.push(`${msgFiles} .msg files for ${ownTypes} harc_msgs/msg types`);

// 2. Every type, byte for byte and decoded.
let bytes = 0;
for (const s of samples) {
  const where = `${s.type}`;
  try {
    const defs = parse(s.ros2msg, { ros2: true });
    const written = new MessageWriter(defs).writeMessage(toWire(s.value, undefined, defs));
    if (hex(written) !== s.cdr) {
      problems.push(`${where}: MessageWriter ${hex(written)} != harc ${s.cdr}`);
    } else {
      bytes += written.length;
    }
    const decoded = new MessageReader(defs).readMessage(Buffer.from(s.cdr, "hex"));
    if (!same(decoded, s.value)) problems.push(`${where}: ros2msg decode ${JSON.stringify(plain(decoded))} != ${JSON.stringify(s.value)}`);
  } catch (e) {
    problems.push(`${where}: ros2msg: ${e.message}`);
  }
  try {
    const defs = parseRos2idl(s.ros2idl);
    const root = defs.findIndex((d) => d.name === s.type);
    if (root < 0) throw new Error(`no definition named ${s.type}`);
    const ordered = [defs[root], ...defs.filter((_, i) => i !== root)];
    const decoded = new MessageReader(ordered).readMessage(Buffer.from(s.cdr, "hex"));
    if (!same(decoded, s.value)) problems.push(`${where}: ros2idl decode ${JSON.stringify(plain(decoded))} != ${JSON.stringify(s.value)}`);
  } catch (e) {
    problems.push(`${where}: ros2idl: ${e.message}`);
  }
}

if (problems.length) {
  console.log(`ros2_msgs cross-check: FAILED (${problems.length} problems)\n  ` + problems.join("\n  "));
  process.exit(1);
}
console.log(`ros2_msgs cross-check: OK — ${msgFiles} .msg and ${srvFiles} .srv files of harc_msgs; ` +
            `${samples.length} types: Foxglove's MessageWriter matches harc's CDR byte for byte ` +
            `(${bytes} bytes), MessageReader decodes harc's CDR from the ros2msg and ros2idl schemas`);
