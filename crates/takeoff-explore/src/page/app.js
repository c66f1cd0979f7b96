// takeoff explore: the page. Hand-written, no library: it draws a few polylines into an
// SVG (which is also the figure the "Figure SVG" button saves) and talks to the server's
// small JSON API. See docs/guide.md, "Exploring by hand".
"use strict";

const TOKEN = document.querySelector('meta[name="token"]').content;
const CLIENT = Math.random().toString(36).slice(2) + Date.now().toString(36);
const SVGNS = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);

const state = {
  init: null,        // /api/init
  effects: [],       // the model's effects
  params: {},        // name -> value
  sim: null,         // the last /api/simulate answer
  specs: [],         // parameter declarations of the current model
  specKey: "",       // the effect list the sliders were built for
  unit: "N",
  inFlight: false,   // a simulation request is out
  pending: false,    // another was asked for meanwhile (sent when the first returns)
  changedAt: null,   // performance.now() of the oldest change not drawn yet
  lastFit: null,     // {params, document} of the last fit
  map: null,
  mapTimer: null,
  busy: false,
};
// Latencies (ms) from a slider's input event to the redrawn curve, for docs/performance.md.
window.exploreStats = { latencies: [], server_ms: [], draw_ms: [], draws: 0, downloads: [] };
window.exploreState = state;

function url(path) {
  return path + (path.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(TOKEN);
}

async function call(path, body) {
  // Maps and simulations coalesce each in their own slot (a map never drops a curve).
  const client = CLIENT + (path === "/api/map" ? ":map" : "");
  const opts = body === undefined
    ? { headers: { "X-Client": client } }
    : { method: "POST", headers: { "X-Client": client, "Content-Type": "application/json" },
        body: JSON.stringify(body) };
  const r = await fetch(url(path), opts);
  if (r.status === 409) return { superseded: true };
  const type = r.headers.get("Content-Type") || "";
  const data = type.startsWith("application/json") ? await r.json() : await r.text();
  if (!r.ok) throw new Error((data && data.error) || data || r.statusText);
  return data;
}

function status(msg, error) {
  const s = $("status");
  s.textContent = msg;
  s.className = error ? "error" : "";
}

function asked() {
  return { effects: state.effects, params: state.params };
}

// ---- simulation, coalesced: one request out at a time, the newest values sent next ----

function requestSim() {
  if (state.changedAt === null) state.changedAt = performance.now();
  if (state.inFlight) { state.pending = true; return; }
  sendSim();
}

async function sendSim() {
  state.inFlight = true;
  state.pending = false;
  const since = state.changedAt;
  state.changedAt = null;
  try {
    const sim = await call("/api/simulate", asked());
    if (!sim.superseded) {
      state.sim = sim;
      const key = sim.effects.join(",");
      if (key !== state.specKey) buildSliders(sim.specs, key);
      // The model's parameters: those the page holds stay (a newer value may be on its
      // way), a new effect's take the server's start, a removed effect's go.
      const params = {};
      for (const k in sim.params) params[k] = k in state.params ? state.params[k] : sim.params[k];
      state.params = params;
      const t0 = performance.now();
      draw();
      window.exploreStats.draw_ms.push(performance.now() - t0);
      if (since !== null) {
        window.exploreStats.latencies.push(performance.now() - since);
        window.exploreStats.server_ms.push(sim.server_ms);
      }
      status(sim.took_off ? "ready" : "the model does not take off in the compared window");
    }
  } catch (e) {
    status(e.message, true);
  }
  state.inFlight = false;
  if (state.pending) sendSim();
}

// ---- sliders ----

function toPos(s, v) {
  if (s.scale === "log") return (Math.log10(v) - Math.log10(s.lower)) / (Math.log10(s.upper) - Math.log10(s.lower));
  return (v - s.lower) / (s.upper - s.lower);
}
function fromPos(s, u) {
  if (s.scale === "log") return Math.pow(10, Math.log10(s.lower) + u * (Math.log10(s.upper) - Math.log10(s.lower)));
  return s.lower + u * (s.upper - s.lower);
}
const STEPS = 2000;

function fmt(v) {
  if (v === null || v === undefined || !isFinite(v)) return "–";
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(3);
  return Number(v.toPrecision(5)).toString();
}

function buildSliders(specs, key) {
  state.specs = specs;
  state.specKey = key;
  const box = $("sliders");
  box.textContent = "";
  const groups = new Map();
  for (const s of specs) {
    if (!groups.has(s.group)) groups.set(s.group, []);
    groups.get(s.group).push(s);
  }
  for (const [g, list] of groups) {
    const div = document.createElement("div");
    div.className = "group";
    const h = document.createElement("h3");
    h.textContent = g;
    div.appendChild(h);
    for (const s of list) div.appendChild(slider(s));
    box.appendChild(div);
  }
}

function slider(s) {
  const row = document.createElement("div");
  row.className = "slider" + (s.free ? "" : " fixed");
  const label = document.createElement("label");
  label.textContent = s.name;
  label.title = s.description + (s.free ? "" : " (fixed in a fit)");
  label.htmlFor = "slider-" + s.name;
  const track = document.createElement("div");
  track.className = "track";
  const input = document.createElement("input");
  input.type = "range";
  input.min = 0; input.max = STEPS; input.step = 1;
  input.id = "slider-" + s.name;
  input.dataset.name = s.name;
  input.title = `${s.lower} … ${s.upper} ${s.unit}, ${s.scale} scale; paper: ${s.default} (${s.default_source})`;
  const v = state.params[s.name] !== undefined ? state.params[s.name] : s.given;
  input.value = Math.round(toPos(s, v) * STEPS);
  track.appendChild(input);
  for (const [cls, val, sym, what] of [["def", s.default, "▲", "paper"], ["given", s.given, "◆", "trial"]]) {
    if (cls === "given" && (s.group !== "touch-down" || val === s.default)) continue;
    const m = document.createElement("span");
    m.className = "mark " + cls;
    m.textContent = sym;
    m.title = what + ": " + val;
    m.style.left = (100 * Math.min(1, Math.max(0, toPos(s, val)))) + "%";
    track.appendChild(m);
  }
  const out = document.createElement("span");
  out.className = "val";
  out.id = "value-" + s.name;
  out.textContent = fmt(v) + " " + s.unit;
  input.addEventListener("input", () => {
    const x = fromPos(s, input.value / STEPS);
    state.params[s.name] = x;
    out.textContent = fmt(x) + " " + s.unit;
    requestSim();
    if (s.name === "k" || s.name === "angle_of_attack_deg") drawMapPoint();
    else scheduleMap();
  });
  row.append(label, track, out);
  return row;
}

function setSliders(params) {
  for (const s of state.specs) {
    const v = params[s.name];
    if (v === undefined) continue;
    const input = $("slider-" + s.name);
    if (input) input.value = Math.round(toPos(s, v) * STEPS);
    const out = $("value-" + s.name);
    if (out) out.textContent = fmt(v) + " " + s.unit;
  }
}

// ---- effects ----

function buildEffects() {
  const box = $("effects");
  box.textContent = "";
  for (const e of state.init.effects) {
    const label = document.createElement("label");
    if (e.discovered) label.className = "discovered";
    label.title = e.description;
    const cb = document.createElement("input");
    cb.type = "checkbox";
    cb.id = "effect-" + e.name;
    cb.checked = state.effects.includes(e.name);
    cb.addEventListener("change", () => {
      state.effects = state.init.effects.map((x) => x.name)
        .filter((n) => $("effect-" + n).checked);
      requestSim();
      scheduleMap();
    });
    label.append(cb, " " + e.name);
    box.appendChild(label);
  }
}

function syncEffects() {
  for (const e of state.init.effects) $("effect-" + e.name).checked = state.effects.includes(e.name);
}

// ---- the figure ----

const FIG = { w: 900, top: { y0: 20, h: 330 }, res: { y0: 385, h: 140 }, x0: 62, x1: 885 };

function el(name, attrs, parent) {
  const e = document.createElementNS(SVGNS, name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}

function niceTicks(lo, hi, n) {
  const span = hi - lo || 1;
  const step0 = span / n;
  const mag = Math.pow(10, Math.floor(Math.log10(step0)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step0);
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push(+v.toPrecision(12));
  return out;
}

function draw() {
  const init = state.init, sim = state.sim;
  if (!init || !sim) return;
  const svg = $("figure");
  svg.textContent = "";
  const scale = state.unit === "BW" ? 1 / init.body_weight_N : 1;
  const unit = state.unit === "BW" ? "BW" : "N";
  const t = init.times;
  const tmax = t[t.length - 1];
  const X = (v) => FIG.x0 + (v / tmax) * (FIG.x1 - FIG.x0);
  const series = [init.fx, init.fy, sim.fx_model, sim.fy_model];
  let lo = Infinity, hi = -Infinity;
  for (const s of series) for (const v of s) { lo = Math.min(lo, v * scale); hi = Math.max(hi, v * scale); }
  const pad = 0.05 * (hi - lo || 1);
  lo -= pad; hi += pad;
  const Y = (v) => FIG.top.y0 + FIG.top.h * (1 - (v * scale - lo) / (hi - lo));
  const res = [0, 1].map((c) => sim[c ? "fy_model" : "fx_model"].map((m, i) => (m - init[c ? "fy" : "fx"][i]) * scale));
  let rmax = 0;
  for (const r of res) for (const v of r) rmax = Math.max(rmax, Math.abs(v));
  rmax = rmax * 1.1 || 1;
  const RY = (v) => FIG.res.y0 + FIG.res.h * (1 - (v + rmax) / (2 * rmax));

  // Phases: the model's passive (impact) phase, and the compared margin after the measured take-off.
  const passiveEnd = sim.summary && sim.summary.passive_end_time_s;
  for (const p of [FIG.top, FIG.res]) {
    if (passiveEnd) el("rect", { x: X(0), y: p.y0, width: X(Math.min(passiveEnd, tmax)) - X(0), height: p.h, fill: "#e8e3f6", class: "phase-passive" }, svg);
    const tc = init.measured_contact_time_s;
    if (tc < tmax) el("rect", { x: X(tc), y: p.y0, width: X(tmax) - X(tc), height: p.h, fill: "#eee", class: "phase-after" }, svg);
    el("rect", { x: FIG.x0, y: p.y0, width: FIG.x1 - FIG.x0, height: p.h, fill: "none", stroke: "#999" }, svg);
  }
  // Axes.
  const axis = { "font-size": 11, fill: "#444", "font-family": "sans-serif" };
  for (const v of niceTicks(lo, hi, 6)) {
    const y = FIG.top.y0 + FIG.top.h * (1 - (v - lo) / (hi - lo));
    el("line", { x1: FIG.x0, x2: FIG.x1, y1: y, y2: y, stroke: v === 0 ? "#888" : "#eee" }, svg);
    el("text", Object.assign({ x: FIG.x0 - 5, y: y + 4, "text-anchor": "end" }, axis), svg).textContent = fmt(v);
  }
  for (const v of niceTicks(-rmax, rmax, 4)) {
    const y = RY(v);
    el("line", { x1: FIG.x0, x2: FIG.x1, y1: y, y2: y, stroke: v === 0 ? "#888" : "#eee" }, svg);
    el("text", Object.assign({ x: FIG.x0 - 5, y: y + 4, "text-anchor": "end" }, axis), svg).textContent = fmt(v);
  }
  for (const v of niceTicks(0, tmax * 1000, 10)) {
    const x = X(v / 1000);
    el("text", Object.assign({ x, y: FIG.res.y0 + FIG.res.h + 14, "text-anchor": "middle" }, axis), svg).textContent = fmt(v);
    el("line", { x1: x, x2: x, y1: FIG.res.y0 + FIG.res.h, y2: FIG.res.y0 + FIG.res.h + 4, stroke: "#888" }, svg);
    el("line", { x1: x, x2: x, y1: FIG.top.y0 + FIG.top.h, y2: FIG.top.y0 + FIG.top.h + 4, stroke: "#888" }, svg);
  }
  el("text", Object.assign({ x: (FIG.x0 + FIG.x1) / 2, y: 555, "text-anchor": "middle" }, axis), svg).textContent = "time from touch-down (ms)";
  el("text", Object.assign({ x: 14, y: FIG.top.y0 + FIG.top.h / 2, transform: `rotate(-90 14 ${FIG.top.y0 + FIG.top.h / 2})`, "text-anchor": "middle" }, axis), svg).textContent = `force (${unit})`;
  el("text", Object.assign({ x: 14, y: FIG.res.y0 + FIG.res.h / 2, transform: `rotate(-90 14 ${FIG.res.y0 + FIG.res.h / 2})`, "text-anchor": "middle" }, axis), svg).textContent = `model − measured (${unit})`;
  el("text", Object.assign({ x: FIG.x1 - 4, y: FIG.top.y0 + 14, "text-anchor": "end", "font-size": 12 }, axis), svg).textContent =
    `${sim.model} · RMSE ${fmt(sim.rmse_N * scale)} ${unit}`;

  const line = (vals, Yf, attrs) => {
    let pts = "";
    for (let i = 0; i < vals.length; i++) pts += X(t[i]).toFixed(1) + "," + Yf(vals[i]).toFixed(1) + " ";
    return el("polyline", Object.assign({ points: pts, fill: "none" }, attrs), svg);
  };
  line(init.fx, Y, { stroke: "#9ec3e6", "stroke-width": 1.2, id: "fx-measured" });
  line(init.fy, Y, { stroke: "#f1b58a", "stroke-width": 1.2, id: "fy-measured" });
  line(sim.fx_model, Y, { stroke: "#1f5fa6", "stroke-width": 2, id: "fx-model" });
  line(sim.fy_model, Y, { stroke: "#c2410c", "stroke-width": 2, id: "fy-model" });
  line(res[0], RY, { stroke: "#1f5fa6", "stroke-width": 1, id: "fx-residual" });
  line(res[1], RY, { stroke: "#c2410c", "stroke-width": 1, id: "fy-residual" });

  // The summary.
  const s = sim.summary || {};
  $("rmse").textContent = `${fmt(sim.rmse_N * scale)} ${unit} (Fx ${fmt(sim.rmse_fx_N * scale)}, Fy ${fmt(sim.rmse_fy_N * scale)})`;
  $("rmse").dataset.value = sim.rmse_N;
  $("contact-time").textContent = s.contact_time_s ? `${fmt(s.contact_time_s * 1000)} ms (measured ${fmt(init.measured_contact_time_s * 1000)})` : "no take-off";
  $("x-jump").textContent = s.x_jump_m ? `${fmt(s.x_jump_m)} m` : "–";
  $("dr-max").textContent = s.dr_max_m !== undefined ? `${fmt(s.dr_max_m * 1000)} mm` : "–";
  $("passive-peak").textContent = s.passive_peak_N ? `${fmt(s.passive_peak_N * scale)} ${unit}` : (s.passive_peak_n ? `${fmt(s.passive_peak_n * scale)} ${unit}` : "none");
  $("model-name").textContent = sim.model;
  $("command").value = commandLine();
  drawMapPoint();
  window.exploreStats.draws++;
  document.body.dataset.ready = "1";
}

// ---- the Fig. 5 map ----

function scheduleMap() {
  clearTimeout(state.mapTimer);
  state.mapTimer = setTimeout(loadMap, 250);
}

async function loadMap() {
  try {
    const m = await call("/api/map", asked());
    if (m.superseded) return;
    state.map = m;
    drawMap();
  } catch (e) {
    state.map = null;
    const svg = $("map");
    svg.textContent = "";
    el("text", { x: 10, y: 20, "font-size": 12 }, svg).textContent = "no map: " + e.message;
  }
}

const MAP = { x0: 50, x1: 360, y0: 10, y1: 290 };

function color(u) {
  // Light yellow (short) to dark blue (long).
  const a = [255, 247, 188], b = [37, 52, 148];
  return `rgb(${a.map((c, i) => Math.round(c + (b[i] - c) * u)).join(",")})`;
}

function drawMap() {
  const m = state.map;
  if (!m) return;
  const svg = $("map");
  svg.textContent = "";
  const nx = m.x_values.length, ny = m.y_values.length;
  const vals = m.x_jump_m.filter((v) => v !== null);
  const lo = Math.min(...vals), hi = Math.max(...vals);
  const cw = (MAP.x1 - MAP.x0) / nx, ch = (MAP.y1 - MAP.y0) / ny;
  for (let i = 0; i < nx; i++) for (let j = 0; j < ny; j++) {
    const v = m.x_jump_m[i * ny + j];
    el("rect", { x: MAP.x0 + i * cw, y: MAP.y1 - (j + 1) * ch, width: cw + 0.5, height: ch + 0.5,
      fill: v === null ? "#ccc" : color((v - lo) / (hi - lo || 1)) }, svg).appendChild(
      document.createElementNS(SVGNS, "title")).textContent =
      `${fmt(m.x_values[i])} deg, ${fmt(m.y_values[j])} N/m: ${v === null ? "no take-off" : fmt(v) + " m"}`;
  }
  const axis = { "font-size": 10, fill: "#444" };
  for (const f of [0, 0.5, 1]) {
    const xv = m.x_values[0] + f * (m.x_values[nx - 1] - m.x_values[0]);
    el("text", Object.assign({ x: MAP.x0 + f * (MAP.x1 - MAP.x0), y: MAP.y1 + 13, "text-anchor": "middle" }, axis), svg).textContent = fmt(xv);
    const yv = m.y_values[0] + f * (m.y_values[ny - 1] - m.y_values[0]);
    el("text", Object.assign({ x: MAP.x0 - 3, y: MAP.y1 - f * (MAP.y1 - MAP.y0) + 3, "text-anchor": "end" }, axis), svg).textContent = fmt(yv / 1000) + "k";
  }
  el("text", Object.assign({ x: (MAP.x0 + MAP.x1) / 2, y: MAP.y1 + 27, "text-anchor": "middle" }, axis), svg).textContent = "angle of attack (deg)";
  // Colour bar.
  for (let q = 0; q < 20; q++) el("rect", { x: 372, y: MAP.y1 - (q + 1) * 14, width: 12, height: 14.5, fill: color(q / 19) }, svg);
  el("text", Object.assign({ x: 387, y: MAP.y1 }, axis), svg).textContent = fmt(+lo.toPrecision(3)) + " m";
  el("text", Object.assign({ x: 387, y: MAP.y1 - 272 }, axis), svg).textContent = fmt(+hi.toPrecision(3)) + " m";
  drawMapPoint();
}

function drawMapPoint() {
  const m = state.map;
  const svg = $("map");
  const old = $("map-point");
  if (old) old.remove();
  if (!m) return;
  const a = state.params.angle_of_attack_deg, k = state.params.k;
  const [x0, x1] = [m.x_values[0], m.x_values[m.x_values.length - 1]];
  const [y0, y1] = [m.y_values[0], m.y_values[m.y_values.length - 1]];
  const cx = MAP.x0 + ((a - x0) / (x1 - x0)) * (MAP.x1 - MAP.x0);
  const cy = MAP.y1 - ((k - y0) / (y1 - y0)) * (MAP.y1 - MAP.y0);
  const inside = cx >= MAP.x0 - 0.5 && cx <= MAP.x1 + 0.5 && cy >= MAP.y0 - 0.5 && cy <= MAP.y1 + 0.5;
  // Off the map: the next map spans the current point (the server widens its axes).
  if (!inside) scheduleMap();
  const g = el("g", { id: "map-point" }, svg);
  el("circle", { cx, cy, r: 6, fill: "none", stroke: inside ? "#d00" : "#999", "stroke-width": 2.5 }, g);
  el("circle", { cx, cy, r: 1.5, fill: "#d00" }, g);
}

// ---- fit and diagnosis ----

async function runJob(kind) {
  if (state.busy) return;
  state.busy = true;
  const bar = $("progress");
  bar.hidden = false; bar.value = 0;
  for (const b of ["fit", "diagnose"]) $(b).disabled = true;
  try {
    status(kind === "fit" ? "fitting from here…" : "fitting, then diagnosing…");
    const started = await call("/api/" + kind, asked());
    if (started.superseded) throw new Error("a fit is already running; wait for it");
    const job = started.job;
    let j;
    for (;;) {
      await new Promise((r) => setTimeout(r, 100));
      j = await call("/api/job?id=" + job);
      bar.value = j.progress || 0;
      if (j.done) break;
      status(`${j.stage}… ${j.evaluations} evaluations`);
    }
    if (j.error) throw new Error(j.error);
    const o = j.outcome;
    state.lastFit = { params: Object.assign({}, o.params), document: o.document };
    await animateTo(o.params);
    // One start (this one): the result's `converged` also asks for a second start
    // reaching the minimum, which only `takeoff fit`'s global search gives; say how LM ended.
    status(`fitted: RMSE ${fmt(o.rmse_N)} N in ${j.evaluations} evaluations; ${o.document.termination}`);
    $("fit").dataset.rmse = o.rmse_N;
    if (o.diagnosis) showDiagnosis(o.diagnosis);
  } catch (e) {
    status(e.message, true);
  } finally {
    bar.hidden = true;
    for (const b of ["fit", "diagnose"]) $(b).disabled = false;
    state.busy = false;
    scheduleMap();
  }
}

// The sliders glide to the optimum (each frame a coalesced simulation), and end on it exactly.
async function animateTo(target) {
  const from = Object.assign({}, state.params);
  const t0 = performance.now(), dur = 400;
  await new Promise((done) => {
    const step = (now) => {
      const u = Math.min(1, (now - t0) / dur);
      const e = u * u * (3 - 2 * u);
      for (const k in target) {
        const s = state.specs.find((x) => x.name === k);
        if (!s || from[k] === undefined) { state.params[k] = target[k]; continue; }
        state.params[k] = u >= 1 ? target[k] : fromPos(s, toPos(s, from[k]) + e * (toPos(s, target[k]) - toPos(s, from[k])));
      }
      setSliders(state.params);
      if (u < 1) { requestSim(); requestAnimationFrame(step); } else done();
    };
    requestAnimationFrame(step);
  });
  state.params = Object.assign({}, target);
  setSliders(state.params);
  // The last frame: wait for any simulation out, then draw exactly the optimum.
  while (state.inFlight) await new Promise((r) => setTimeout(r, 5));
  state.changedAt = null;
  await sendSim();
}

function showDiagnosis(d) {
  const ol = $("candidates");
  ol.textContent = "";
  const known = new Set(state.init.effects.map((e) => e.name));
  for (const c of d.candidates) {
    const li = document.createElement("li");
    li.className = c.significant ? "sig" : "";
    li.dataset.effect = c.effect;
    li.textContent = c.rmse_after_N !== null && c.rmse_after_N !== undefined
      ? `${c.effect}: refitted, RMSE ${fmt(c.rmse_after_N)} N (Δ ${fmt(c.delta_rmse_N)} N, ΔBIC ${fmt(c.delta_bic)})${c.significant ? " — significant" : ""}`
      : `${c.effect}: screened only (gain ${fmt(c.screen_gain)}), not refitted`;
    li.title = c.explanation || "";
    if (known.has(c.effect)) {
      li.addEventListener("click", () => {
        if (!state.effects.includes(c.effect)) state.effects = state.effects.concat([c.effect]);
        syncEffects();
        requestSim();
        scheduleMap();
        status(`added ${c.effect}: “Fit from here” fits it`);
      });
    } else {
      li.title = "freeing the touch-down state: not an effect to add here; " + li.title;
    }
    ol.appendChild(li);
  }
  $("verdict").textContent = typeof d.verdict === "string" ? d.verdict : (d.verdict && d.verdict.text) || "";
}

// ---- saving ----

function download(name, type, text) {
  window.exploreStats.downloads.push({ name, type, text });
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

function atLastFit() {
  const f = state.lastFit;
  if (!f) return false;
  return Object.keys(f.params).every((k) => state.params[k] === f.params[k]) &&
    f.document.effects.length === state.effects.length &&
    f.document.effects.every((e) => state.effects.includes(e));
}

async function save() {
  try {
    if (atLastFit()) {
      download("fit.json", "application/json", JSON.stringify(state.lastFit.document, null, 2) + "\n");
      status("saved the fit's result document (fit.json)");
    } else {
      const doc = await call("/api/document", asked());
      download("simulate.json", "application/json", JSON.stringify(doc, null, 2) + "\n");
      status("saved the hand-set values as a `takeoff simulate --json` document (simulate.json); fit to save a fit result");
    }
  } catch (e) { status(e.message, true); }
}

function commandLine() {
  const sim = state.sim;
  if (!sim) return "";
  const sets = sim.specs.filter((s) => s.name !== "touchdown_shift_s")
    .map((s) => `--set ${s.name}=${Number(state.params[s.name].toPrecision(6))}`);
  return `takeoff simulate --effects ${sim.effects.join(",")} ${sets.join(" ")}`;
}

async function copyCommand() {
  const text = commandLine();
  $("command").value = text;
  try { await navigator.clipboard.writeText(text); status("command line copied"); }
  catch (_) { $("command").select(); status("select the command line above and copy it"); }
}

async function csv() {
  try {
    const text = await call("/api/curves.csv", asked());
    download("curves.csv", "text/csv", text);
  } catch (e) { status(e.message, true); }
}

function svgFile() {
  const svg = $("figure").cloneNode(true);
  svg.setAttribute("xmlns", SVGNS);
  download("figure.svg", "image/svg+xml", '<?xml version="1.0" encoding="UTF-8"?>\n' + svg.outerHTML + "\n");
}

// ---- start ----

async function start() {
  try {
    const init = await call("/api/init");
    state.init = init;
    state.effects = init.start.effects.slice();
    state.params = Object.assign({}, init.start.params);
    state.startParams = Object.assign({}, init.start.params);
    $("trial").textContent = `${init.trial} · ${init.start.label} · body weight ${fmt(init.body_weight_N)} N`;
    buildEffects();
    await sendSim();
    loadMap();
  } catch (e) {
    status("cannot load: " + e.message, true);
  }
}

$("fit").addEventListener("click", () => runJob("fit"));
$("diagnose").addEventListener("click", () => runJob("diagnose"));
$("save").addEventListener("click", save);
$("copy").addEventListener("click", copyCommand);
$("csv").addEventListener("click", csv);
$("svg").addEventListener("click", svgFile);
$("reset").addEventListener("click", () => {
  state.effects = state.init.start.effects.slice();
  state.params = Object.assign({}, state.startParams);
  state.specKey = "";
  syncEffects();
  requestSim();
  scheduleMap();
});
for (const r of document.querySelectorAll('input[name="unit"]')) {
  r.addEventListener("change", () => { state.unit = r.value; draw(); });
}
start();
