// Reads MCAP files with the reference reader (@mcap/core from npm, installed in tests/mcap/node) and
// checks them as a viewer would need them:
//   node check_mcap.mjs [--topics /a,/b] FILE...
// - the stream reader reads every record with CRC validation, and the indexed reader opens the summary;
// - the summary's statistics equal the records counted by the stream reader (messages, per channel,
//   schemas, channels, chunks), and the indexed reader yields every message;
// - every channel is JSON with a JSON schema whose title is the schema's name, every message parses
//   as JSON, and the schemas are Foxglove's (foxglove.*) or holoplan's own (holoplan.*);
// - with --topics, each named topic is there.
// Prints one JSON line per file and exits 1 when any check fails.
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, "node", "package.json"));
const { McapIndexedReader, McapStreamReader } = await import(require.resolve("@mcap/core"));

function fail(file, what) {
  throw new Error(`${file}: ${what}`);
}

async function check(file, topics) {
  const bytes = new Uint8Array(await readFile(file));
  const counts = {};
  const perChannel = new Map();
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  let record;
  while ((record = stream.nextRecord())) {
    counts[record.type] = (counts[record.type] ?? 0) + 1;
    if (record.type === "Message") {
      perChannel.set(record.channelId, (perChannel.get(record.channelId) ?? 0) + 1);
      JSON.parse(new TextDecoder().decode(record.data));
    }
  }
  if (!stream.done()) fail(file, "the stream reader did not reach the end");

  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const stats = reader.statistics;
  if (!stats) fail(file, "no Statistics record in the summary");
  const messages = counts.Message ?? 0;
  if (Number(stats.messageCount) !== messages) fail(file, `statistics: ${stats.messageCount} messages, stream: ${messages}`);
  if (stats.channelCount !== reader.channelsById.size) fail(file, "statistics' channel count differs from the summary's channels");
  if (stats.schemaCount !== reader.schemasById.size) fail(file, "statistics' schema count differs from the summary's schemas");
  if (stats.chunkCount !== reader.chunkIndexes.length) fail(file, "statistics' chunk count differs from the chunk indexes");
  for (const [channel, count] of stats.channelMessageCounts) {
    if (Number(count) !== (perChannel.get(channel) ?? 0)) fail(file, `channel ${channel}: statistics ${count}, stream ${perChannel.get(channel) ?? 0}`);
  }
  let indexed = 0;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    if (!reader.channelsById.has(m.channelId)) fail(file, `message on unknown channel ${m.channelId}`);
    ++indexed;
  }
  if (indexed !== messages) fail(file, `the indexed reader yields ${indexed} messages, the stream ${messages}`);

  const schemas = {};
  const found = new Set();
  for (const channel of reader.channelsById.values()) {
    found.add(channel.topic);
    if (channel.messageEncoding !== "json") fail(file, `${channel.topic}: message encoding '${channel.messageEncoding}'`);
    const schema = reader.schemasById.get(channel.schemaId);
    if (!schema) fail(file, `${channel.topic}: schema ${channel.schemaId} is not in the summary`);
    if (schema.encoding !== "jsonschema") fail(file, `${schema.name}: schema encoding '${schema.encoding}'`);
    if (!/^(foxglove|holoplan)\.[A-Za-z]+$/.test(schema.name)) fail(file, `unexpected schema name '${schema.name}'`);
    const parsed = JSON.parse(new TextDecoder().decode(schema.data));
    if (parsed.title !== schema.name) fail(file, `${schema.name}: the JSON schema's title is '${parsed.title}'`);
    schemas[channel.topic] = schema.name;
  }
  for (const t of topics) if (!found.has(t)) fail(file, `no channel ${t}`);
  return { file: path.basename(file), records: counts, messages, chunks: reader.chunkIndexes.length, schemas };
}

const args = process.argv.slice(2);
let topics = [];
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === "--topics") topics = args[++i].split(",").filter((t) => t);
  else files.push(args[i]);
}
if (files.length === 0) {
  console.error("usage: node check_mcap.mjs [--topics /a,/b] FILE...");
  process.exit(2);
}
let failed = false;
for (const file of files) {
  try {
    console.log(JSON.stringify(await check(file, topics)));
  } catch (e) {
    console.error(`check_mcap: ${e.message}`);
    failed = true;
  }
}
process.exit(failed ? 1 : 0);
