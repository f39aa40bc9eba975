// A page's stream without a browser: the dashboard's own protocol over `ws` (pinned in
// package.json). Reads COUNT telemetry messages and prints, as one JSON line, the batch numbers'
// gaps (messages the server did not send this client), the telemetry seq gaps (samples the
// dashboard did not take from DDS), the rows received and the server's last count of this
// client's sent and dropped messages. Asserts nothing (test_foxglove.py).
//   node dashboard_stream.mjs ws://HOST:PORT/ws COUNT
import WebSocket from "ws";

const [url, countText] = process.argv.slice(2);
const count = Number(countText);
const out = { errors: [], messages: 0, rows: 0, batchGaps: 0, seqGaps: 0, firstBatch: null, lastBatch: null };
const ws = new WebSocket(url);
let seqCol = -1, lastSeq = null;
const timer = setTimeout(() => { out.errors.push("no " + count + " telemetry messages within 300 s"); finish(); }, 300000);
function finish() {
  clearTimeout(timer);
  ws.close();
  console.log(JSON.stringify(out));
  process.exit(0);
}
ws.on("error", (e) => { out.errors.push(String(e)); finish(); });
ws.on("message", (data) => {
  const m = JSON.parse(data.toString());
  if (m.type === "hello") {
    seqCol = m.telemetry_fields.findIndex((f) => f.name === "seq");
    out.client = m.client;
    out.helloBatch = m.telemetry_batch;
    return;
  }
  if (m.type === "client") { out.clientStats = { sent: m.sent, dropped: m.dropped, queued: m.queued }; return; }
  if (m.type !== "telemetry") return;
  if (out.lastBatch !== null && m.batch !== out.lastBatch + 1) out.batchGaps++;
  if (out.firstBatch === null) out.firstBatch = m.batch;
  out.lastBatch = m.batch;
  for (const r of m.rows) {
    if (lastSeq !== null && r[seqCol] !== lastSeq + 1) out.seqGaps++;
    lastSeq = r[seqCol];
  }
  out.rows += m.rows.length;
  if (++out.messages >= count) finish();
});
