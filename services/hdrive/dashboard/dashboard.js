// The page of `hdrive dashboard`: one WebSocket (/ws) carries JSON messages from the server
// (hello, telemetry, status, client, event, ack, param; docs/dashboard.md) and the page's
// commands and parameter requests.
"use strict";

const PLOTS = [
  { title: "Positions and references [m]", series: ["x", "y1", "y2", "r_x_ref", "r_y_ref"] },
  { title: "Tracking errors [m]", series: ["e_r_x", "e_r_y"] },
  { title: "Servo errors [m]", series: ["e_x", "e_y1", "e_y2"] },
  { title: "Commanded currents [A]", series: ["i_x", "i_y1", "i_y2"] },
  { title: "Link angle [rad] and rate [rad/s]", series: ["theta", "theta_dot"] },
];
const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"];
const KEEP_S = 600;           // what the page keeps, the longest window
// Enumeration names: the server's (signals/enums.h), from its hello message.
let LIFECYCLE = [], SUPERVISOR = [], SEVERITY = [];

const state = {
  fields: [], index: {},       // telemetry field names, name -> column
  cols: null,                  // one plain array per field, oldest first
  samples: 0, paused: false, dirty: true,
  services: {}, lastBeat: {},  // service_id -> status, heartbeat change time
  requestId: 0,
};
const $ = (id) => document.getElementById(id);
const plots = [];

function setupPlots() {
  const width = Math.max(400, $("plots").clientWidth);
  for (const p of PLOTS) {
    const el = document.createElement("div");
    el.className = "plot";
    $("plots").appendChild(el);
    const opts = {
      title: p.title, width, height: 170,
      scales: { x: { time: false } },
      axes: [{ label: "t [s]" }, {}],
      series: [{ label: "t" }, ...p.series.map((s, i) => ({ label: s, stroke: COLORS[i % COLORS.length], width: 1 }))],
      legend: { live: false },
    };
    plots.push({ spec: p, plot: new uPlot(opts, [[], ...p.series.map(() => [])], el), shown: 0 });
  }
  window.addEventListener("resize", () => {
    const w = Math.max(400, $("plots").clientWidth);
    for (const p of plots) p.plot.setSize({ width: w, height: 170 });
    state.dirty = true;
  });
}

function addRows(rows) {
  const t = state.index.t;
  for (const r of rows) {
    const n = state.cols[t].length;
    if (n > 0 && r[t] < state.cols[t][n - 1]) {  // the source restarted: its clock began again
      for (const c of state.cols) c.length = 0;
    }
    for (let i = 0; i < r.length; i++) state.cols[i].push(r[i]);
  }
  state.samples += rows.length;
  // Trim what is older than the longest window (in chunks: splice is O(n)).
  const ts = state.cols[t];
  if (ts.length > 0 && ts[ts.length - 1] - ts[0] > KEEP_S * 1.1) {
    const cut = lowerBound(ts, ts[ts.length - 1] - KEEP_S);
    for (const c of state.cols) c.splice(0, cut);
  }
  if (rows.length > 0) {
    const last = rows[rows.length - 1];
    $("state").textContent = SUPERVISOR[last[state.index.state]] ?? last[state.index.state];
  }
  $("samples").textContent = state.samples;
  state.dirty = true;
}

function lowerBound(a, v) {
  let lo = 0, hi = a.length;
  while (lo < hi) { const m = (lo + hi) >> 1; if (a[m] < v) lo = m + 1; else hi = m; }
  return lo;
}

// The window's samples for one plot; above two per pixel, each pixel's samples become their
// minimum and maximum (in time order), so a long window keeps every peak at a drawable size.
function windowData(spec, widthPx) {
  const ts = state.cols[state.index.t];
  const win = Number($("window").value);
  const end = ts.length ? ts[ts.length - 1] : 0;
  const from = lowerBound(ts, end - win);
  const n = ts.length - from;
  const cols = spec.series.map((s) => state.cols[state.index[s]]);
  if (n <= 2 * widthPx) {
    return [ts.slice(from), ...cols.map((c) => c.slice(from))];
  }
  const xs = [], ys = cols.map(() => []);
  const per = n / widthPx;
  for (let b = 0; b < widthPx; b++) {
    const i0 = from + Math.floor(b * per), i1 = Math.min(ts.length, from + Math.floor((b + 1) * per));
    if (i1 <= i0) continue;
    xs.push(ts[i0], ts[i1 - 1]);
    cols.forEach((c, k) => {
      let lo = Infinity, hi = -Infinity, ilo = i0, ihi = i0;
      for (let i = i0; i < i1; i++) {
        const v = c[i];
        if (v < lo) { lo = v; ilo = i; }
        if (v > hi) { hi = v; ihi = i; }
      }
      if (ilo <= ihi) ys[k].push(lo, hi); else ys[k].push(hi, lo);
    });
  }
  return [xs, ...ys];
}

// At most 10 redraws per second: smooth enough to watch, and it leaves the lab PC's CPU alone.
const DRAW_MS = 100;
let lastDraw = 0;
function draw(now) {
  if (state.dirty && !state.paused && state.cols && now - lastDraw >= DRAW_MS) {
    lastDraw = now;
    let shown = 0;
    for (const p of plots) {
      const data = windowData(p.spec, p.plot.bbox.width / devicePixelRatio || 600);
      p.shown = data[0].length;
      shown = Math.max(shown, p.shown);
      p.plot.setData(data);
    }
    $("shown").textContent = shown + " points per series drawn";
    state.dirty = false;
  }
  requestAnimationFrame(draw);
}

function fmtUs(s) { return (s * 1e6).toFixed(1) + " us"; }

function renderServices() {
  const body = $("services").tBodies[0];
  body.innerHTML = "";
  const now = performance.now();
  for (const s of Object.values(state.services).sort((a, b) => a.name.localeCompare(b.name))) {
    const tr = body.insertRow();
    if (now - (state.lastBeat[s.service_id]?.at ?? now) > 2000) tr.className = "stale";
    tr.dataset.service = s.name;
    const cells = [s.name, s.host, LIFECYCLE[s.lifecycle] ?? s.lifecycle, s.heartbeat, s.uptime.toFixed(1) + " s", s.cycles,
      s.overruns, fmtUs(s.period_mean) + " / " + fmtUs(s.period_max), fmtUs(s.exec_mean) + " / " + fmtUs(s.exec_max),
      s.fault_code ? `${s.fault_name ?? ""} (${s.fault_code})` : "", s.detail];
    cells.forEach((v, i) => {
      const td = tr.insertCell();
      td.textContent = v;
      if (i >= 3 && i <= 6) td.className = "num";
      if (i === 2 && s.lifecycle === 3) td.className = "bad";
    });
  }
}

function addEvent(e) {
  const tr = $("events").tBodies[0].insertRow(0);
  tr.className = "sev-" + e.severity;
  const who = Object.values(state.services).find((s) => s.service_id === e.service_id);
  for (const v of [e.t.toFixed(3), who ? who.name : e.service_id, SEVERITY[e.severity] ?? e.severity, e.code_name ? `${e.code_name} (${e.code})` : e.code, e.message]) {
    tr.insertCell().textContent = v;
  }
  while ($("events").tBodies[0].rows.length > 200) $("events").tBodies[0].deleteRow(-1);
}

function addAck(a) {
  const li = document.createElement("li");
  li.dataset.command = a.command;
  li.dataset.argument = a.argument || "";
  li.dataset.accepted = a.accepted ? "true" : "false";
  li.className = a.accepted ? "ok" : "bad";
  const what = a.command + (a.argument ? " " + a.argument : "");
  li.textContent = what + ": " + (a.accepted ? "accepted" : "refused") + " - " + (a.reason ?? a.error ?? "") +
    (a.state ? " (state " + a.state + ")" : "");
  $("acks").prepend(li);
}

const PARAM_SERVICES = ["supervisor", "servo", "telemetry"];

function fmtValue(v) { return Number.isInteger(v) ? String(v) : String(Number(v.toPrecision(10))); }

// One table per service from its list answer; each row's input and button send a set.
function renderParamTable(service, params) {
  let box = document.querySelector(`#param-tables div[data-service="${service}"]`);
  if (!box) {
    box = document.createElement("div");
    box.dataset.service = service;
    box.innerHTML = `<h3>${service}</h3><table class="params"><thead><tr><th>name</th><th>value</th><th>unit</th>` +
      `<th>bounds</th><th>default</th><th></th><th>new value</th></tr></thead><tbody></tbody></table>`;
    // Keep the services in a fixed order whatever order their answers come in.
    const boxes = [...$("param-tables").children];
    const next = boxes.find((b) => PARAM_SERVICES.indexOf(b.dataset.service) > PARAM_SERVICES.indexOf(service));
    $("param-tables").insertBefore(box, next || null);
  }
  const body = box.querySelector("tbody");
  body.innerHTML = "";
  for (const p of params) {
    const tr = body.insertRow();
    tr.dataset.name = p.name;
    tr.title = p.detail;
    for (const v of [p.name, fmtValue(p.value), p.unit, "[" + fmtValue(p.min) + ", " + fmtValue(p.max) + "]",
      fmtValue(p.default), p.live ? "live" : "idle-only"]) tr.insertCell().textContent = v;
    tr.cells[1].className = "num value";
    const td = tr.insertCell();
    const input = document.createElement("input");
    input.type = "text";
    input.size = 8;
    input.dataset.name = p.name;
    const button = document.createElement("button");
    button.textContent = "set";
    button.disabled = !state.paramsAllowed;
    const send = () => {
      const v = Number(input.value);
      if (input.value.trim() === "" || !Number.isFinite(v)) {
        addParamAnswer({ service, names: [p.name], values: [input.value], accepted: false,
          message: "refused (wrong_type): " + p.name + ": '" + input.value + "' is not a number (not sent)" });
        return;
      }
      sendParam({ op: "set", service, names: [p.name], values: [v] });
    };
    button.addEventListener("click", send);
    input.addEventListener("keydown", (e) => { if (e.key === "Enter") send(); });
    td.append(input, button);
  }
}

function updateParamValues(service, params) {
  for (const p of params) {
    const cell = document.querySelector(`#param-tables div[data-service="${service}"] tr[data-name="${p.name}"] td.value`);
    if (cell) cell.textContent = fmtValue(p.value);
  }
}

function addParamAnswer(a) {
  const li = document.createElement("li");
  li.dataset.service = a.service;
  li.dataset.name = (a.names || []).join(",");
  li.dataset.accepted = a.accepted ? "true" : "false";
  li.className = a.accepted ? "ok" : "bad";
  const what = a.service + " " + (a.names || []).map((n, i) => n + " = " + a.values[i]).join(", ");
  if (a.accepted) {
    const p = (a.parameters || [])[0];
    li.textContent = what + ": in force" + (p && p.sample ? " from sample " + p.sample : "");
  } else {
    li.textContent = what + ": " + a.message;
  }
  $("param-answers").prepend(li);
  while ($("param-answers").children.length > 20) $("param-answers").lastChild.remove();
}

function sendParam(req) {
  if (!ws || ws.readyState !== WebSocket.OPEN) return;
  ws.send(JSON.stringify({ type: "param", id: ++state.requestId, ...req }));
}

let ws = null;
function connect() {
  const token = new URLSearchParams(location.search).get("token");
  ws = new WebSocket((location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws" +
    (token ? "?token=" + encodeURIComponent(token) : ""));
  ws.onopen = () => { $("connection").textContent = "connected"; $("connection").className = "ok"; };
  ws.onclose = () => {
    $("connection").textContent = "disconnected, retrying";
    $("connection").className = "bad";
    setTimeout(connect, 1000);
  };
  ws.onmessage = (ev) => {
    const m = JSON.parse(ev.data);
    switch (m.type) {
      case "hello":
        LIFECYCLE = m.names.lifecycle.map((n) => (n === "fault" ? "FAULT" : n));
        SUPERVISOR = m.names.supervisor_state;
        SEVERITY = m.names.severity;
        state.fields = m.telemetry_fields.map((f) => f.name);
        state.index = Object.fromEntries(state.fields.map((n, i) => [n, i]));
        state.cols = state.fields.map(() => []);
        state.samples = 0;
        $("domain").textContent = "domain " + m.domain;
        document.querySelectorAll("#commands button").forEach((b) => { b.disabled = !m.commands; });
        state.paramsAllowed = m.parameters;
        state.lastBatch = m.telemetry_batch;
        $("param-answers").innerHTML = "";
        PARAM_SERVICES.forEach((service) => sendParam({ op: "list", service }));
        $("events").tBodies[0].innerHTML = "";
        $("acks").innerHTML = "";
        m.events.forEach(addEvent);
        m.acks.forEach(addAck);
        addRows(m.history);
        break;
      case "telemetry":
        // Consecutive batch numbers: a gap is a message this page was not sent (its queue was full).
        if (state.lastBatch !== undefined && m.batch !== state.lastBatch + 1) state.batchGaps = (state.batchGaps || 0) + 1;
        state.lastBatch = m.batch;
        addRows(m.rows);
        break;
      case "param":
        if (m.op === "set") {
          addParamAnswer(m);
          if (m.accepted) updateParamValues(m.service, m.parameters);
        } else if (m.accepted) {
          renderParamTable(m.service, m.parameters);
        } else {
          const box = document.createElement("p");
          box.className = "bad";
          box.textContent = m.service + ": " + m.message;
          $("param-tables").append(box);
        }
        break;
      case "status": {
        const now = performance.now();
        for (const s of m.services) {
          const prev = state.lastBeat[s.service_id];
          if (!prev || prev.beat !== s.heartbeat) state.lastBeat[s.service_id] = { beat: s.heartbeat, at: now };
          state.services[s.service_id] = s;
        }
        renderServices();
        break;
      }
      case "client":
        $("client").textContent = "this page: " + m.sent + " sent, " + m.dropped + " dropped";
        break;
      case "event": addEvent(m.event); break;
      case "ack": addAck(m); break;
    }
  };
}

function sendCommand(command, argument) {
  if (!ws || ws.readyState !== WebSocket.OPEN) return;
  ws.send(JSON.stringify({ type: "command", id: ++state.requestId, command, argument: argument || "" }));
}

// Samples per second, for the header.
let lastCount = 0;
setInterval(() => { $("rate").textContent = (state.samples - lastCount) + " samples/s"; lastCount = state.samples; }, 1000);

document.querySelectorAll("#commands button").forEach((b) => {
  b.addEventListener("click", () => sendCommand(b.dataset.command, b.dataset.argument));
});
$("pause").addEventListener("click", () => {
  state.paused = !state.paused;
  $("pause").textContent = state.paused ? "resume" : "pause";
  state.dirty = true;
});
$("window").addEventListener("change", () => { state.dirty = true; });
window.hdriveDashboard = state;  // for tests and the console
window.hdrivePlots = plots;
setupPlots();
connect();
requestAnimationFrame(draw);
