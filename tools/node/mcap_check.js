// node mcap_check.js FILE [TOPIC]: reads an MCAP file with @mcap/core, both ways (the indexed reader through
// the summary and its chunk and message indexes; the stream reader record by record), checks that
// they agree, validates every message of a foxglove.* schema against @foxglove/schemas' published
// JSON Schema and every other one against the schema in the file (ajv), and prints a JSON summary:
// records per opcode, messages per topic, schemas, and with TOPIC its messages under `dump` (tests only).
'use strict';
const fs = require('fs');
const { McapIndexedReader, McapStreamReader } = require('@mcap/core');
const foxglove = require('@foxglove/schemas/jsonschema');
const Ajv = require('ajv');

async function main() {
  const file = process.argv[2], topic = process.argv[3];
  const dump = [];
  const bytes = fs.readFileSync(file);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length)),
  };
  const indexed = await McapIndexedReader.Initialize({ readable });
  const ajv = new Ajv({ strict: false, allErrors: true });
  const validators = new Map();
  const topics = {};
  const schemas = {};
  let indexedCount = 0;
  const invalid = [];
  for await (const m of indexed.readMessages()) {
    const ch = indexed.channelsById.get(m.channelId);
    const sc = indexed.schemasById.get(ch.schemaId);
    schemas[ch.topic] = sc.name;
    topics[ch.topic] = (topics[ch.topic] || 0) + 1;
    ++indexedCount;
    if (!validators.has(sc.id)) {
      const name = sc.name.replace(/^foxglove\./, '');
      const schema = sc.name.startsWith('foxglove.') ? foxglove[name] : JSON.parse(new TextDecoder().decode(sc.data));
      if (!schema) throw new Error(`${sc.name}: no such published schema`);
      validators.set(sc.id, ajv.compile(schema));
    }
    const v = validators.get(sc.id);
    const msg = JSON.parse(new TextDecoder().decode(m.data));
    if (!v(msg) && invalid.length < 5) invalid.push({ topic: ch.topic, errors: v.errors });
    if (ch.topic === topic) dump.push(msg);
  }
  // The stream reader: every record in file order, CRCs checked.
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.length));
  const records = {};
  let streamMessages = 0;
  for (let r; (r = stream.nextRecord()); ) {
    records[r.type] = (records[r.type] || 0) + 1;
    if (r.type === 'Message') ++streamMessages;
  }
  if (!stream.done()) throw new Error('the stream reader did not reach the end');
  const stats = indexed.statistics;
  console.log(JSON.stringify({
    messages: indexedCount, stream_messages: streamMessages, statistics_messages: stats ? Number(stats.messageCount) : null,
    chunks: indexed.chunkIndexes.length, topics, schemas, records, invalid, dump,
  }));
}

main().catch((e) => { console.error(e.stack || e.message || e); process.exit(1); });
