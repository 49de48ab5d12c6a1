// Independent reader check: reads an MCAP file that harc wrote with the @mcap/core package
// (the reference TypeScript implementation) twice — through the summary and indexes
// (McapIndexedReader) and record by record with CRC validation (McapStreamReader) — and
// compares channels, schemas and message counts with an expectation file.
//   node mcap_crosscheck.mjs FILE.mcap EXPECTED.json
// EXPECTED.json: {"channels": {"/topic": {"schema": "pkg/msg/T", "schema_encoding": "ros2idl",
//                 "message_encoding": "cdr", "count": N, "schema_contains": "struct T"}}}
// Exits 0 and prints "mcap cross-check: OK ..." when everything matches, 1 otherwise.
import { readFileSync } from "node:fs";
import { openIndexed, requireNpm } from "./mcap_reader.mjs";

const { McapStreamReader } = requireNpm("@mcap/core");

const [file, expectedFile] = process.argv.slice(2);
const expected = JSON.parse(readFileSync(expectedFile, "utf8"));
const problems = [];
const check = (ok, what) => { if (!ok) problems.push(what); };

// 1. Indexed: summary section, chunk indexes, message indexes.
const { reader: indexed, close } = await openIndexed(file);
const byTopic = new Map();
for (const ch of indexed.channelsById.values()) byTopic.set(ch.topic, ch);
const indexedCounts = new Map();
for await (const msg of indexed.readMessages()) {
  const topic = indexed.channelsById.get(msg.channelId).topic;
  indexedCounts.set(topic, (indexedCounts.get(topic) ?? 0) + 1);
}
await close();

// 2. Streamed: every record in order, chunk CRCs validated.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(readFileSync(file));
const streamCounts = new Map();
const streamChannels = new Map();
let sawFooter = false;
for (let rec; (rec = stream.nextRecord()); ) {
  if (rec.type === "Channel") streamChannels.set(rec.id, rec.topic);
  if (rec.type === "Message") {
    const topic = streamChannels.get(rec.channelId);
    streamCounts.set(topic, (streamCounts.get(topic) ?? 0) + 1);
  }
  if (rec.type === "Footer") sawFooter = true;
}
check(stream.done(), "stream reader did not reach the end of the file");
check(sawFooter, "stream reader saw no footer");

for (const [topic, want] of Object.entries(expected.channels)) {
  const ch = byTopic.get(topic);
  if (!ch) { problems.push(`channel ${topic} missing`); continue; }
  const schema = indexed.schemasById.get(ch.schemaId);
  check(schema && schema.name === want.schema, `${topic}: schema name ${schema?.name} != ${want.schema}`);
  check(schema && schema.encoding === want.schema_encoding, `${topic}: schema encoding ${schema?.encoding}`);
  check(ch.messageEncoding === want.message_encoding, `${topic}: message encoding ${ch.messageEncoding}`);
  if (want.schema_contains) {
    const text = new TextDecoder().decode(schema?.data ?? new Uint8Array());
    check(text.includes(want.schema_contains), `${topic}: schema text lacks "${want.schema_contains}"`);
  }
  const stat = indexed.statistics?.channelMessageCounts.get(ch.id);
  if (want.count !== undefined) {
    check(stat === BigInt(want.count), `${topic}: statistics count ${stat} != ${want.count}`);
    check(indexedCounts.get(topic) === want.count, `${topic}: indexed read ${indexedCounts.get(topic)} != ${want.count}`);
    check(streamCounts.get(topic) === want.count, `${topic}: stream read ${streamCounts.get(topic)} != ${want.count}`);
  } else {
    check(stat > 0n && indexedCounts.get(topic) === Number(stat) && streamCounts.get(topic) === Number(stat),
          `${topic}: counts disagree (statistics ${stat}, indexed ${indexedCounts.get(topic)}, stream ${streamCounts.get(topic)})`);
  }
}
check(byTopic.size === Object.keys(expected.channels).length,
      `channel count ${byTopic.size} != ${Object.keys(expected.channels).length}`);

if (problems.length) {
  console.log("mcap cross-check: FAILED\n  " + problems.join("\n  "));
  process.exit(1);
}
const total = [...indexedCounts.values()].reduce((a, b) => a + b, 0);
console.log(`mcap cross-check: OK — ${byTopic.size} channels, ${total} messages, ` +
            `${indexed.chunkIndexes.length} chunks read by @mcap/core (indexed and streamed)`);
