// The page: one WebSocket to the server (python/laban/view/messages.py has the format),
// the panels drawn from the latest state once per animation frame. The state is on
// window.labanView for people and tests: `last` is the estimate shown (with its
// sample), `model()` the quaternion the 3-D board shows.
import { Board3D } from "./board3d.js";
import { drawAttitude, drawCompass } from "./instruments.js";
import { Trace } from "./traces.js";
import { Sphere } from "./sphere.js";

const $ = (id) => document.getElementById(id);
const state = { last: null, hello: null, field: null, calibration: null, frames: 0, messages: 0, connected: false };
window.labanView = state;

function tryWebGL(make, element, what) {
  try {
    return make(element);
  } catch (error) {
    const note = $("model-note");
    note.textContent = `The ${what} needs WebGL, which this browser did not give (${error.message}).`;
    note.classList.remove("hidden");
    return null;
  }
}

const board = tryWebGL((e) => new Board3D(e), $("model"), "3-D board");
const sphere = tryWebGL((e) => new Sphere(e), $("sphere"), "calibration sphere");
state.model = () => (board ? board.quaternion() : null);

const traces = {
  angles: new Trace($("trace-angles"), [
    { name: "roll", color: "#ef5350" }, { name: "pitch", color: "#66bb6a" }, { name: "heading", color: "#42a5f5" },
    { name: "heading truth", color: "#ffb74d", dashed: true },
  ], { wraps: [2, 3] }),
  acc: new Trace($("trace-acc"), xyz()),
  gyr: new Trace($("trace-gyr"), xyz()),
  mag: new Trace($("trace-mag"), xyz()),
};
function xyz() {
  return [{ name: "x", color: "#ef5350" }, { name: "y", color: "#66bb6a" }, { name: "z", color: "#42a5f5" }];
}

const fmt = (v, unit = "°") => (v == null ? "–" : v.toFixed(1) + unit);

function onHello(m) {
  state.hello = m;
  const kind = { sim: "simulated board (real firmware in simavr)", board: "board on", log: "log replay of" }[m.source];
  $("source").textContent = `${kind} ${m.source === "sim" ? "" : m.name}${m.firmware ? " · firmware " + m.firmware : ""}`;
  document.body.classList.toggle("no-truth", m.source === "board");
  $("cal-upload").dataset.allowed = m.can_upload ? "1" : "";
  if (sphere) sphere.setBins(m.bins);
  Object.values(traces).forEach((t) => t.clear());
}

function onAttitude(m) {
  state.last = m;
  traces.angles.push(m.t_s, [m.roll_deg, m.pitch_deg, m.heading_deg, m.truth ? m.truth.heading_deg : null]);
}

function onRaw(m) {
  traces.acc.push(m.t_s, m.acc_ms2);
  traces.gyr.push(m.t_s, m.gyr_dps);
  if (m.mag_ut) traces.mag.push(m.t_s, m.mag_ut);
}

function onField(m) {
  state.field = m;
  const banner = $("disturbance");
  $("field").textContent =
    `field ${fmt(m.magnitude_ut, " µT")} (expected ${fmt(m.expected_ut, " µT")}) · dip ${fmt(m.dip_deg)} (expected ${fmt(m.expected_dip_deg)})`;
  if (m.disturbed || m.field_used === false) {
    banner.innerHTML = "";
    const head = document.createElement("strong");
    head.textContent = !m.disturbed ? "Heading held by the gyroscope: " : m.calibrated ? "Magnetic disturbance: " : "Heading not trustworthy: ";
    banner.append(head, document.createTextNode(m.reasons.join("; ") + (m.advice ? " — " + m.advice : "")));
    banner.classList.remove("hidden");
    banner.classList.toggle("bad", m.disturbed && m.calibrated);
  } else {
    banner.classList.add("hidden");
  }
}

function onCalibration(m) {
  state.calibration = m;
  if (sphere) sphere.update(m.points, m.bins, m.minimum);
  $("coverage").textContent = `${m.count} readings · coverage ${m.coverage_percent.toFixed(0)} %` +
    (m.missing_faces.length ? ` · missing: ${m.missing_faces.join(", ")}` : "") + (m.active ? " · recording" : "");
  $("coverage-bar").style.width = `${m.coverage_percent}%`;
  const q = m.quality;
  const rows = q ? [
    ["fit spread", `${q.spread_percent} % of the field`], ["fit coverage", `${q.coverage_percent} %`],
    ["condition", q.condition], ["uncertainty", `${q.uncertainty_percent} %`], ["outliers", q.outliers],
    ["dip", `${fmt(q.dip_deg)} (expected ${fmt(q.expected_dip_deg)})`], ["hard iron", `${q.hard_iron_ut.join(", ")} µT`],
  ] : [];
  const list = $("quality");
  list.innerHTML = "";
  for (const [k, v] of rows) {
    const dt = document.createElement("dt"), dd = document.createElement("dd");
    dt.textContent = k;
    dd.textContent = v;
    list.append(dt, dd);
  }
  $("cal-problem").textContent = m.problem || (q && q.warnings.length ? q.warnings.join("; ") : "");
  $("cal-upload").disabled = !(m.ready && $("cal-upload").dataset.allowed);
}

function onUpload(m) {
  $("upload-state").textContent = `upload ${m.state}${m.state === "sending" ? " " + Math.round(100 * m.progress) + " %" : ""}: ${m.text}`;
}

function onBoard(m) {
  if (m.level === "stat") {
    $("status").textContent = "board: " + m.text;
    return;
  }
  const item = document.createElement("li");
  item.className = m.level;
  item.textContent = `${m.level}: ${m.text}`;
  const list = $("messages");
  list.prepend(item);
  while (list.children.length > 50) list.lastChild.remove();
}

const handlers = {
  hello: onHello, attitude: onAttitude, raw: onRaw, field: onField, calibration: onCalibration,
  upload: onUpload, board: onBoard, end: (m) => onBoard({ level: "warn", text: m.text }),
};

let socket = null;
function connect() {
  const url = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`;
  socket = new WebSocket(url);
  socket.onopen = () => { state.connected = true; $("connection").textContent = "live"; $("connection").className = "pill on"; };
  socket.onclose = () => {
    state.connected = false;
    $("connection").textContent = "offline";
    $("connection").className = "pill off";
    setTimeout(connect, 2000);
  };
  socket.onmessage = (event) => {
    const m = JSON.parse(event.data);
    state.messages++;
    (handlers[m.type] || (() => {}))(m);
  };
}
function send(request) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(request));
}
$("cal-start").onclick = () => send({ type: "calibrate", action: "start" });
$("cal-stop").onclick = () => send({ type: "calibrate", action: "stop" });
$("cal-reset").onclick = () => send({ type: "calibrate", action: "reset" });
$("cal-upload").onclick = () => send({ type: "upload" });
state.send = send;

function frame() {
  const m = state.last;
  if (m) {
    const truth = m.truth || {};
    $("roll").textContent = fmt(m.roll_deg);
    $("pitch").textContent = fmt(m.pitch_deg);
    const heading = $("heading");
    heading.textContent = fmt(m.heading_deg);
    heading.dataset.sample = String(m.sample);
    if (board && m.q) board.setQuaternion(m.q); // the model, the numbers and the rose show one sample
    $("roll-truth").textContent = fmt(truth.roll_deg);
    $("pitch-truth").textContent = fmt(truth.pitch_deg);
    $("heading-truth").textContent = fmt(truth.heading_deg);
    drawAttitude($("attitude"), m.roll_deg, m.pitch_deg);
    drawCompass($("compass"), m.heading_deg, truth.heading_deg);
  } else {
    drawAttitude($("attitude"), 0, 0);
    drawCompass($("compass"), null, null);
  }
  Object.values(traces).forEach((t) => t.draw());
  if (board) board.render();
  if (sphere) sphere.render();
  state.frames++;
  requestAnimationFrame(frame);
}
connect();
requestAnimationFrame(frame);
