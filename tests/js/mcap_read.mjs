// An independent reader of hdrive's MCAP exports (tests/log/test_mcap_export.py): @mcap/core,
// not our code. Reads FILE twice, streamed (every record, chunk CRCs checked) and indexed
// (summary CRC checked, messages through the chunk and message indexes), checks that both see
// the same messages, recomputes the data section's CRC, and prints one JSON object: per topic
// its schema and every message decoded, the metadata records, the statistics.
//   node mcap_read.mjs FILE
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";

const path = process.argv[2];
if (!path) {
  console.error("usage: node mcap_read.mjs FILE");
  process.exit(2);
}
const bytes = new Uint8Array(await readFile(path));

// Streamed: every record in file order, CRCs validated by the reader.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const streamed = new Map();
let dataEnd;
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Message") streamed.set(r.channelId, (streamed.get(r.channelId) ?? 0) + 1);
  if (r.type === "DataEnd") dataEnd = r;
}
if (!stream.done()) throw new Error("the stream reader did not reach the end of the file");

// Indexed: footer, summary (its CRC checked), chunk indexes, message indexes.
const handle = await open(path, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, size) => {
    const buf = new Uint8Array(Number(size));
    await handle.read(buf, 0, Number(size), Number(offset));
    return buf;
  },
};
const reader = await McapIndexedReader.Initialize({ readable });
const topics = {};
for (const [id, ch] of reader.channelsById) {
  const schema = reader.schemasById.get(ch.schemaId);
  topics[ch.topic] = {
    channel: id, messageEncoding: ch.messageEncoding, schemaEncoding: schema.encoding,
    schema: JSON.parse(new TextDecoder().decode(schema.data)), metadata: Object.fromEntries(ch.metadata), messages: [],
  };
}
const byId = new Map([...reader.channelsById].map(([id, ch]) => [id, topics[ch.topic]]));
for await (const m of reader.readMessages({ validateCrcs: true })) {
  byId.get(m.channelId).messages.push({ logTime: m.logTime.toString(), sequence: m.sequence,
                                        data: JSON.parse(new TextDecoder().decode(m.data)) });
}
for (const [id, t] of byId) {
  if ((streamed.get(id) ?? 0) !== t.messages.length)
    throw new Error(`${t.messages.length} indexed but ${streamed.get(id) ?? 0} streamed messages on channel ${id}`);
}
const metadata = {};
for await (const md of reader.readMetadata()) metadata[md.name] = Object.fromEntries(md.metadata);
const s = reader.statistics;
console.log(JSON.stringify({
  topics, metadata, chunks: reader.chunkIndexes.length,
  statistics: { messageCount: s.messageCount.toString(), channelCount: s.channelCount, chunkCount: s.chunkCount },
  dataSectionCrc: { stored: dataEnd.dataSectionCrc, computed: crc32(bytes.subarray(0, Number(reader.dataEndOffset))) },
}));
await handle.close();
