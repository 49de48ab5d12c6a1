// Foxglove's decoder chain on a bag: reads FILE.mcap with @mcap/core, parses every schema as
// Foxglove does (ros2msg: @foxglove/rosmsg with ros2: true; ros2idl: @foxglove/ros2idl-parser)
// and decodes EVERY message of EVERY channel with @foxglove/rosmsg2-serialization's
// MessageReader; MessageWriter must then write the decoded value back to the recorded bytes —
// every data byte equal (a schema that decoded without error but with the wrong layout would
// not). Two differences are allowed and counted, both padding: the alignment gaps CDR leaves
// (MessageWriter zeroes them; Fast CDR 1.x does not, so a reused buffer's old bytes show),
// found by recording where CdrWriter.align pads, and up to 3 trailing bytes that round the
// payload up to 4 (Fast DDS's serialized payload length). Any error, any channel without a
// schema, any data byte that differs fails the check.
//   node mcap_decode_check.mjs FILE.mcap [MIN_CHANNELS]
import { openIndexed, requireNpm } from "./mcap_reader.mjs";

const { parse } = requireNpm("@foxglove/rosmsg");
const { parseRos2idl } = requireNpm("@foxglove/ros2idl-parser");
const { MessageReader, MessageWriter } = requireNpm("@foxglove/rosmsg2-serialization");
const { CdrWriter } = requireNpm("@foxglove/cdr");  // the instance MessageWriter uses

// Where the writer pads: CdrWriter.align fills [offset, offset + padding) with zeros.
let padRanges = null;
const align = CdrWriter.prototype.align;
CdrWriter.prototype.align = function (size, bytesToWrite) {
  const start = this.offset;
  const r = align.call(this, size, bytesToWrite);
  if (padRanges && this.offset > start) padRanges.push([start, this.offset]);
  return r;
};
function dataBytesDiffer(recorded, again, pads) {
  if (recorded.length < again.length || recorded.length - again.length > 3) return true;
  if (recorded.length !== again.length && recorded.length % 4 !== 0) return true;
  const isPad = new Uint8Array(again.length);
  for (const [a, b] of pads) isPad.fill(1, a, b);
  for (let i = 0; i < again.length; i++) {
    if (recorded[i] !== again[i] && !isPad[i]) return true;
  }
  for (let i = again.length; i < recorded.length; i++) if (recorded[i] !== 0) return true;
  return false;
}

const [file, minChannelsArg] = process.argv.slice(2);
const minChannels = Number(minChannelsArg ?? 1);
const { reader, close } = await openIndexed(file);
const problems = [];
const readers = new Map();  // channel id -> {reader, writer} | null (broken schema, reported)
for (const ch of reader.channelsById.values()) {
  const schema = reader.schemasById.get(ch.schemaId);
  if (!schema) { problems.push(`${ch.topic}: no schema`); readers.set(ch.id, null); continue; }
  const text = new TextDecoder().decode(schema.data);
  try {
    let defs;
    if (schema.encoding === "ros2msg") {
      defs = parse(text, { ros2: true });
    } else if (schema.encoding === "ros2idl") {
      const all = parseRos2idl(text);
      const root = all.find((d) => d.name === schema.name);
      if (!root) throw new Error(`no definition named ${schema.name}`);
      defs = [root, ...all.filter((d) => d !== root)];
    } else {
      throw new Error(`schema encoding ${schema.encoding} is not ros2msg or ros2idl`);
    }
    if (ch.messageEncoding !== "cdr") throw new Error(`message encoding ${ch.messageEncoding}`);
    readers.set(ch.id, { reader: new MessageReader(defs), writer: new MessageWriter(defs) });
  } catch (e) {
    problems.push(`${ch.topic} [${schema.name}, ${schema.encoding}]: ${e.message}`);
    readers.set(ch.id, null);
  }
}
const decoded = new Map();
let dirtyPadding = 0;  // messages whose alignment gaps hold non-zero bytes (informational)
for await (const msg of reader.readMessages()) {
  const r = readers.get(msg.channelId);
  if (!r) continue;
  const topic = reader.channelsById.get(msg.channelId).topic;
  try {
    const value = r.reader.readMessage(msg.data);
    padRanges = [];
    const again = r.writer.writeMessage(value);
    const pads = padRanges;
    padRanges = null;
    if (dataBytesDiffer(msg.data, again, pads)) {
      throw new Error(`decoded, but writes back as ${again.length} bytes whose data differ ` +
                      `from the ${msg.data.length} recorded`);
    }
    if (Buffer.compare(Buffer.from(again), Buffer.from(msg.data.subarray(0, again.length))) !== 0)
      ++dirtyPadding;
    decoded.set(topic, (decoded.get(topic) ?? 0) + 1);
  } catch (e) {
    problems.push(`${topic}: message at ${msg.logTime}: ${e.message}`);
    if (problems.length > 50) break;
  }
}
await close();
for (const ch of reader.channelsById.values()) {
  if (readers.get(ch.id) && !decoded.get(ch.topic)) {
    const n = reader.statistics?.channelMessageCounts.get(ch.id) ?? 0n;
    if (n > 0n) problems.push(`${ch.topic}: none of its ${n} messages decoded`);
  }
}
if (reader.channelsById.size < minChannels)
  problems.push(`${reader.channelsById.size} channels, expected at least ${minChannels}`);
const total = [...decoded.values()].reduce((a, b) => a + b, 0);
const expected = Number(reader.statistics?.messageCount ?? 0n);
if (total !== expected) problems.push(`decoded ${total} of ${expected} messages`);
if (problems.length) {
  console.log("mcap decode check: FAILED\n  " + problems.join("\n  "));
  process.exit(1);
}
console.log(`mcap decode check: OK — ${readers.size} channels, all ${total} messages decoded and written back ` +
            `with the same data bytes by @foxglove/rosmsg2-serialization; ${dirtyPadding} carried ` +
            `non-zero alignment padding (${[...decoded.keys()].sort().join(", ")})`);
