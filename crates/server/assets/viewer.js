// roboroute viewer: load or paste a mission, plan it with POST /plan, draw the routes and show
// each robot's energy against its capacity. No dependencies; served by the roboroute binary.
"use strict";

const SVG_NS = "http://www.w3.org/2000/svg";
const W = 800, H = 600, MARGIN = 30;
const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
  "#17becf", "#bcbd22", "#7f7f7f"];
const $ = (id) => document.getElementById(id);
let current = { mission: null, plan: null };

function colour(k) {
  return k < PALETTE.length ? PALETTE[k] : `hsl(${(k * 137.508) % 360}, 65%, 45%)`;
}

function setStatus(text, state) {
  const s = $("status");
  s.textContent = text;
  s.dataset.state = state;
}

function el(name, attrs, parent) {
  const e = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

// An HTML element (`el` makes SVG ones, which an HTML list does not render).
function html(name, attrs, parent) {
  const e = document.createElement(name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function fmt(x) {
  return typeof x === "number" ? (Math.round(x * 100) / 100).toString() : "-";
}

// Positions of every id the drawing needs (network nodes, or depot and sites).
function positions(m) {
  const pos = new Map();
  if (m.network && Array.isArray(m.network.nodes)) {
    for (const n of m.network.nodes) pos.set(String(n.id), [n.x, n.y]);
  }
  // On a grid map, cells are [column, row from the top]; grid path nodes are named "x,y".
  const put = (o) => {
    if (o && typeof o.x === "number" && typeof o.y === "number") pos.set(String(o.id), [o.x, o.y]);
    else if (o && Array.isArray(o.cell) && o.cell.length === 2) pos.set(String(o.id), [o.cell[0], -o.cell[1]]);
  };
  put(m.depot);
  (m.sites || []).forEach(put);
  return pos;
}

// Adds the grid cells a plan's paths name ("x,y") to `pos`.
function addCells(pos, plan) {
  for (const r of plan ? plan.routes : []) {
    for (const id of r.path || []) {
      const c = /^(-?\d+),(-?\d+)$/.exec(String(id));
      if (c && !pos.has(String(id))) pos.set(String(id), [Number(c[1]), -Number(c[2])]);
    }
  }
}

// Grid maps fetched from GET /maps/NAME, by file name: the map, or null when it failed.
const maps = new Map();

// The map of mission `m` when it is on a grid map and fetched; fetches it (and draws again)
// otherwise.
function gridOf(m) {
  if (!m.map || typeof m.map.file !== "string") return null;
  const name = m.map.file.split(/[\\/]/).pop();
  if (maps.has(name)) return maps.get(name);
  maps.set(name, null);
  fetch(`/maps/${encodeURIComponent(name)}`)
    .then((res) => (res.ok ? res.json() : null))
    .catch(() => null)
    .then((g) => {
      maps.set(name, g);
      if (g && current.mission === m) draw(m, current.plan);
    });
  return null;
}

// The map's obstacle cells and the cells the mission blocks, one rectangle per run of cells.
function drawGrid(g, m, P) {
  const cell = (x, y, len, cls) => {
    const [ax, ay] = P([x - 0.5, -(y - 0.5)]), [bx, by] = P([x + len - 0.5, -(y + 0.5)]);
    el("rect", { x: ax.toFixed(1), y: ay.toFixed(1), width: (bx - ax).toFixed(1),
      height: (by - ay).toFixed(1), class: cls }, $("obstacles"));
  };
  for (const [x, y, len] of g.obstacles) cell(x, y, len, "obstacle");
  for (const b of m.map.blocked || []) if (Array.isArray(b) && b.length === 2) cell(b[0], b[1], 1, "blocked");
}

function projector(pos, extra = []) {
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const [x, y] of [...pos.values(), ...extra]) {
    x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
  if (!isFinite(x0)) return null;
  const s = Math.min((W - 2 * MARGIN) / Math.max(x1 - x0, 1e-9), (H - 2 * MARGIN) / Math.max(y1 - y0, 1e-9));
  const ox = (W - s * (x1 - x0)) / 2, oy = (H - s * (y1 - y0)) / 2;
  return ([x, y]) => [ox + s * (x - x0), H - (oy + s * (y - y0))];
}

function clear() {
  for (const g of ["obstacles", "network", "routes", "sites", "depot"]) $(g).replaceChildren();
}

// Draws the mission, and the plan's routes when there is one.
function draw(m, plan) {
  clear();
  if (!m) return;
  const pos = positions(m);
  if (m.map) addCells(pos, plan);
  const grid = gridOf(m);
  // The whole map in view, corners included.
  const corners = grid ? [[-0.5, 0.5], [grid.width - 0.5, -(grid.height - 0.5)]] : [];
  const P = projector(pos, corners);
  if (!P) return;
  if (grid) drawGrid(grid, m, P);
  if (m.network && Array.isArray(m.network.arcs)) {
    for (const a of m.network.arcs) {
      const p = pos.get(String(a.from)), q = pos.get(String(a.to));
      if (!p || !q) continue;
      const [x1, y1] = P(p), [x2, y2] = P(q);
      el("line", { x1, y1, x2, y2, class: `arc ${a.status || "two-way"}` }, $("network"));
    }
  }
  const colourOf = new Map();
  if (plan) {
    plan.routes.forEach((r, k) => {
      const ids = r.path ? r.path.map(String) : [String(m.depot.id), ...r.sites.map(String), String(m.depot.id)];
      const pts = ids.map((id) => pos.get(id)).filter(Boolean).map(P);
      el("polyline", {
        points: pts.map(([x, y]) => `${x.toFixed(1)},${y.toFixed(1)}`).join(" "),
        class: "route", stroke: colour(k), "data-robot": String(r.robot), "data-index": String(k),
      }, $("routes"));
      r.sites.forEach((s) => colourOf.set(String(s), colour(k)));
    });
  }
  const unassigned = new Set(plan ? plan.unassigned.map((u) => String(u.site)) : []);
  const maxTask = Math.max(1, ...(m.sites || []).map((s) => s.task_energy || 0));
  for (const s of m.sites || []) {
    const p = pos.get(String(s.id));
    if (!p) continue;
    const [cx, cy] = P(p);
    const r = 3 + 6 * Math.sqrt((s.task_energy || 0) / maxTask);
    const c = el("circle", { cx, cy, r, class: unassigned.has(String(s.id)) ? "site unassigned" : "site",
      fill: colourOf.get(String(s.id)) || "#bbb", "data-site": String(s.id) }, $("sites"));
    el("title", {}, c).textContent = `${s.id}: task energy ${s.task_energy || 0}`;
  }
  const d = pos.get(String(m.depot && m.depot.id));
  if (d) {
    const [x, y] = P(d);
    el("rect", { x: x - 7, y: y - 7, width: 14, height: 14, class: "depot" }, $("depot"));
    el("text", { x: x + 9, y: y - 9 }, $("depot")).textContent = String(m.depot.id);
  }
}

function showPlan(plan) {
  $("feasible").textContent = String(plan.feasible);
  $("route-count").textContent = String(plan.routes.length);
  $("total-distance").textContent = fmt(plan.total_distance);
  $("proof").textContent = plan.proof || "none (not the exact method)";
  $("total-energy").textContent = fmt(plan.total_energy);
  $("crossings").textContent = plan.crossings === null ? "n/a" : String(plan.crossings);
  // Against the cheapest plan with crossings the search found (best method, crossings avoided).
  $("price").textContent = plan.price
    ? `${fmt(plan.price.percent)}% (against ${fmt(plan.price.with_crossings)})` : "n/a";
  $("unassigned").textContent = plan.unassigned.length
    ? plan.unassigned.map((u) => `${u.site} (${u.reason})`).join(", ") : "none";
  const body = $("energies").tBodies[0];
  body.replaceChildren();
  plan.routes.forEach((r, k) => {
    const tr = body.insertRow();
    tr.className = "energy-row";
    tr.dataset.robot = String(r.robot);
    tr.dataset.energy = String(r.energy);
    tr.dataset.capacity = String(r.capacity);
    const sw = document.createElement("span");
    sw.className = "swatch";
    sw.style.background = colour(k);
    const name = tr.insertCell();
    name.append(sw, String(r.robot));
    tr.insertCell().textContent = String(r.sites.length);
    const bar = document.createElement("div");
    bar.className = "bar";
    const fill = document.createElement("div");
    fill.className = "fill";
    fill.style.width = `${Math.min(100, (100 * r.energy) / r.capacity)}%`;
    fill.style.background = colour(k);
    bar.appendChild(fill);
    const bound = r.limits && r.limits.energy ? r.limits.energy.bound : r.capacity;
    if (bound < r.capacity) {
      const b = document.createElement("div");
      b.className = "bound";
      b.style.left = `${(100 * bound) / r.capacity}%`;
      b.title = "capacity less reserve";
      bar.appendChild(b);
    }
    bar.title = `${fmt(r.energy)} of ${fmt(r.capacity)}`;
    tr.insertCell().appendChild(bar);
    const e = tr.insertCell();
    e.className = "energy";
    e.textContent = fmt(r.energy);
    const c = tr.insertCell();
    c.className = "capacity";
    c.textContent = fmt(r.capacity);
  });
  const text = JSON.stringify(plan, null, 2);
  $("plan-json").textContent = text;
  const a = $("download");
  if (a.href) URL.revokeObjectURL(a.href);
  a.href = URL.createObjectURL(new Blob([text], { type: "application/json" }));
  a.download = `${plan.instance || "plan"}.plan.json`;
  a.hidden = false;
}

// The mission in the text box: a JSON object, or the text of a .vrp file.
function missionInput() {
  const text = $("mission").value;
  if (!text.trim()) throw new Error("no mission: load an example, open a file or paste one");
  if (text.trim().startsWith("{")) {
    try { return JSON.parse(text); } catch (e) { throw new Error(`mission: invalid JSON: ${e.message}`); }
  }
  return text;
}

function options() {
  const o = { method: $("method").value, crossings: $("crossings-opt").value,
    objective: $("objective").value };
  const t = parseFloat($("time-limit").value);
  if (isFinite(t)) o.time_limit = t;
  const s = parseInt($("seed").value, 10);
  if (isFinite(s)) o.seed = s;
  return o;
}

async function post(path, body) {
  const res = await fetch(path, { method: "POST", headers: { "content-type": "application/json" },
    body: JSON.stringify(body) });
  const data = await res.json().catch(() => ({ error: `answer ${res.status} is not JSON` }));
  if (!res.ok) throw new Error(`${res.status}: ${data.error || "error"}`);
  return data;
}

async function plan() {
  let mission;
  try { mission = missionInput(); } catch (e) { setStatus(e.message, "error"); return; }
  current = { mission: typeof mission === "object" ? mission : null, plan: null };
  draw(current.mission, null);
  setStatus("planning...", "busy");
  $("plan").disabled = true;
  const t0 = performance.now();
  try {
    const p = await post("/plan", { mission, options: options() });
    current.plan = p;
    draw(current.mission, p);
    showPlan(p);
    $("check").disabled = false;
    $("verdict").textContent = "";
    showCrossingPairs(p.crossing_routes || []);
    const ms = Math.round(performance.now() - t0);
    setStatus(`planned ${p.routes.length} routes in ${ms} ms${p.feasible ? "" : " (not feasible: see unassigned)"}`, "done");
  } catch (e) {
    setStatus(e.message, "error");
  } finally {
    $("plan").disabled = false;
  }
}

// Routes `ks` (indices in the plan) stand out on the map, the others fade; none: all as drawn.
function highlight(ks) {
  for (const line of $("routes").children) {
    const on = ks.includes(Number(line.dataset.index));
    line.classList.toggle("highlight", ks.length > 0 && on);
    line.classList.toggle("dim", ks.length > 0 && !on);
  }
}

// Pairs of routes that cross listed one by one (as `roboroute check` does); the rest are counted.
const SHOWN_PAIRS = 20;

// The pair whose routes stay highlighted (clicked, or chosen with the keyboard), or null.
let pinned = null;

// The routes (indices in the plan) of a listed pair `li`.
const routesOf = (li) => li.dataset.routes.split(" ").map(Number);

// Pair `li` pinned, or unpinned when it was; the map highlights the pinned pair's routes, or
// none.
function pin(li) {
  const again = pinned === li;
  if (pinned) pinned.classList.remove("pinned");
  pinned = again ? null : li;
  if (pinned) pinned.classList.add("pinned");
  highlight(pinned ? routesOf(pinned) : []);
}

// The pairs of routes that cross, `{routes: [k, l], crossings}` by the routes' places in the
// plan, by robot. A pair's routes stand out on the map while the pointer or the keyboard's focus
// is on it, and stay so once it is clicked (or Enter pressed on it) until it is clicked again.
function showCrossingPairs(pairs) {
  pinned = null;
  highlight([]);
  const list = $("crossing-pairs");
  list.replaceChildren();
  list.hidden = pairs.length === 0;
  if (!pairs.length) return;
  const robot = (k) => (current.plan.routes[k] ? String(current.plan.routes[k].robot) : "?");
  html("li", {}, list).textContent = "routes that cross (crossings):";
  for (const p of pairs.slice(0, SHOWN_PAIRS)) {
    const ks = p.routes;
    const li = html("li", { class: "crossing-pair", "data-routes": ks.join(" "),
      "data-crossings": String(p.crossings), tabindex: "0" }, list);
    const sw = (k) => html("span", { class: "swatch",
      style: `background: ${k >= 0 ? colour(k) : "#bbb"}` });
    li.append(sw(ks[0]), `robot ${robot(ks[0])} and `, sw(ks[1]), `robot ${robot(ks[1])}: ${p.crossings}`);
    li.onmouseenter = li.onfocus = () => highlight(ks);
    li.onmouseleave = li.onblur = () => highlight(pinned ? routesOf(pinned) : []);
    li.onclick = () => pin(li);
    li.onkeydown = (ev) => {
      if (ev.key === "Enter" || ev.key === " ") {
        ev.preventDefault();
        pin(li);
      }
    };
  }
  if (pairs.length > SHOWN_PAIRS) {
    html("li", {}, list).textContent = `and ${pairs.length - SHOWN_PAIRS} more pairs of routes`;
  }
}

async function check() {
  if (!current.plan) return;
  const v = $("verdict");
  try {
    const r = await post("/check", { mission: missionInput(), plan: current.plan });
    v.className = r.valid ? "valid" : "invalid";
    v.textContent = r.valid ? "checker: valid" : `checker: ${r.violations.join("; ")}`;
    // The checker names routes by label, in the plan's order.
    const index = new Map(r.routes.map((c, k) => [c.route, k]));
    showCrossingPairs((r.crossing_routes || []).map((p) => ({
      routes: p.routes.map((label) => index.get(label) ?? -1), crossings: p.crossings })));
  } catch (e) {
    v.className = "invalid";
    v.textContent = `checker: ${e.message}`;
  }
}

async function loadExample(name) {
  const res = await fetch(`/examples/${encodeURIComponent(name)}`);
  if (!res.ok) throw new Error(`example ${name}: ${res.status}`);
  const text = await res.text();
  $("mission").value = text;
  current = { mission: JSON.parse(text), plan: null };
  draw(current.mission, null);
  setStatus(`loaded ${name}`, "idle");
}

async function init() {
  const names = await (await fetch("/examples")).json();
  for (const n of names) {
    const o = document.createElement("option");
    o.value = o.textContent = n;
    $("example").appendChild(o);
  }
  $("load-example").onclick = () => loadExample($("example").value).catch((e) => setStatus(e.message, "error"));
  $("plan").onclick = plan;
  $("check").onclick = check;
  $("file").onchange = async (ev) => {
    const f = ev.target.files[0];
    if (!f) return;
    $("mission").value = await f.text();
    try { current = { mission: missionInput(), plan: null }; } catch (e) { current = { mission: null, plan: null }; }
    draw(typeof current.mission === "object" ? current.mission : null, null);
    setStatus(`opened ${f.name}`, "idle");
  };
  const q = new URLSearchParams(location.search);
  for (const [param, id] of [["method", "method"], ["time_limit", "time-limit"], ["seed", "seed"],
    ["crossings", "crossings-opt"], ["objective", "objective"]]) {
    if (q.has(param)) $(id).value = q.get(param);
  }
  if (q.has("example")) {
    $("example").value = q.get("example");
    await loadExample(q.get("example"));
    if (q.get("plan") === "1") await plan();
    if (q.get("plan") === "1" && q.get("check") === "1") await check();
    // `pair=N`: the N-th pair of routes that cross (from 0) pinned, for a link to it.
    if (q.has("pair")) {
      const pair = document.querySelectorAll("#crossing-pairs .crossing-pair")[Number(q.get("pair"))];
      if (pair) pin(pair);
    }
  }
}

init().catch((e) => setStatus(e.message, "error"));
