// A Foxglove WebSocket protocol client from npm (@foxglove/ws-protocol over the `ws` package,
// both pinned in package.json) against `hdrive dashboard`:
//   node foxglove_client.mjs ws://HOST:PORT/ SAMPLES SET_NAME OK_VALUE BAD_VALUE
// Takes serverInfo and the advertised channels, subscribes to hdrive/telemetry and decodes
// SAMPLES messages, reads SET_NAME and hdrive.supervisor.k0, sets SET_NAME to OK_VALUE and then to
// BAD_VALUE (expected refused), unsubscribes, and prints what it saw as one JSON line.
// It asserts nothing itself: test_foxglove.py judges the JSON and the run log.
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;  // a CommonJS package: its exports come as the default

const [url, samplesText, setName, okValue, badValue] = process.argv.slice(2);
const wanted = Number(samplesText);
const out = { errors: [], step: "connect", statuses: [], samples: [], inFlightAtUnsubscribe: 0, afterRoundTrip: 0 };
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const decoder = new TextDecoder();
const waiters = new Map();  // parameterValues id -> resolve
let channels = null, telemetrySub = null, phase = "subscribed", onChannels = null, onSamples = null;

client.on("error", (e) => out.errors.push("socket: " + String(e && e.message ? e.message : e)));
client.on("serverInfo", (info) => { out.serverInfo = info; });
client.on("status", (s) => out.statuses.push({ level: s.level, message: s.message }));
client.on("advertise", (cs) => {
  channels = cs;
  out.channels = cs.map((c) => ({ id: c.id, topic: c.topic, encoding: c.encoding, schemaName: c.schemaName,
    schemaEncoding: c.schemaEncoding, schema: c.schema }));
  if (onChannels) onChannels();
});
client.on("message", (m) => {
  if (m.subscriptionId !== telemetrySub) { out.errors.push("message for unknown subscription " + m.subscriptionId); return; }
  if (phase === "unsubscribing") { out.inFlightAtUnsubscribe++; return; }
  if (phase === "unsubscribed") { out.afterRoundTrip++; return; }
  if (out.samples.length >= wanted) return;
  const bytes = new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength);
  out.samples.push({ timestamp: m.timestamp.toString(), sample: JSON.parse(decoder.decode(bytes)) });
  if (out.samples.length >= wanted && onSamples) onSamples();
});
client.on("parameterValues", (p) => {
  const w = waiters.get(p.id);
  if (w) { waiters.delete(p.id); w(p.parameters); }
});

// Each wait bounds a hang (the machine is shared and loaded); nothing is timed.
const within = (what, promise, ms = 120000) => Promise.race([promise,
  new Promise((_, reject) => setTimeout(() => reject(new Error("no " + what + " within " + ms / 1000 + " s")), ms))]);
const parameters = (send, id) => within("parameterValues " + id, new Promise((resolve) => { waiters.set(id, resolve); send(); }));

try {
  out.step = "advertise";
  if (!channels) await within("advertise", new Promise((resolve) => { onChannels = resolve; }));
  const telemetry = channels.find((c) => c.topic === "hdrive/telemetry");
  if (!telemetry) throw new Error("hdrive/telemetry not advertised");
  out.step = "subscribe";
  const samplesDone = new Promise((resolve) => { onSamples = resolve; });
  telemetrySub = client.subscribe(telemetry.id);
  await within(wanted + " samples", samplesDone);
  out.step = "getParameters";
  out.got = await parameters(() => client.getParameters([setName, "supervisor.k0"], "get-1"), "get-1");
  out.all = (await parameters(() => client.getParameters([], "get-all"), "get-all")).map((p) => p.name);
  out.step = "setParameters ok";
  out.setOk = await parameters(() => client.setParameters([{ name: setName, value: Number(okValue) }], "set-ok"), "set-ok");
  out.step = "setParameters refused";
  const statusesBefore = out.statuses.length;
  out.setBad = await parameters(() => client.setParameters([{ name: setName, value: Number(badValue) }], "set-bad"), "set-bad");
  out.badStatuses = out.statuses.slice(statusesBefore);
  out.step = "unsubscribe";
  client.unsubscribe(telemetrySub);
  phase = "unsubscribing";
  // The server handles a client's messages in order and answers on one queue: a sample that
  // arrives after this round trip's answer was sent after the unsubscribe (a defect).
  await parameters(() => client.getParameters(["supervisor.k1"], "after-unsubscribe"), "after-unsubscribe");
  phase = "unsubscribed";
  out.step = "unsubscribed";
  await parameters(() => client.getParameters(["supervisor.k1"], "after-unsubscribe-2"), "after-unsubscribe-2");
} catch (e) {
  out.errors.push(out.step + ": " + String(e));
}
client.close();
console.log(JSON.stringify(out));
process.exit(0);
