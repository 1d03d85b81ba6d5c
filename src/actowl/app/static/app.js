// The actowl map page: no build step, no external assets. Talks to the API of `actowl serve`.
"use strict";

const token = new URLSearchParams(location.search).get("token");
const SVG = "http://www.w3.org/2000/svg";
const state = { scene: null, colors: {}, ownership: {}, question: null, highlight: null, bounds: null, labels: null };

// This tab's client id, made once and kept for the tab's life (sessionStorage): the server
// keeps a clarification question for the client whose answer raised it, and "Undo" takes back
// this tab's own last answer, not someone else's on another phone.
const client = (() => {
  const made = () => "tab-" + Array.from(crypto.getRandomValues(new Uint8Array(12)),
    (b) => b.toString(16).padStart(2, "0")).join("");
  try {
    let id = sessionStorage.getItem("actowl-client");
    if (!id) { id = made(); sessionStorage.setItem("actowl-client", id); }
    return id;
  } catch (err) { return made(); }  // storage refused: one id for this page's life
})();

// A write always sends a JSON body with its Content-Type, even one that names nothing (undo
// sends {}): the server refuses a write without it (415), which keeps other sites' pages out.
// It names this tab (X-Actowl-Client).
async function api(path, body) {
  const headers = { "Accept": "application/json" };
  if (token) headers["Authorization"] = "Bearer " + token;
  const init = { headers };
  if (body !== undefined) {
    init.method = "POST";
    headers["Content-Type"] = "application/json";
    headers["X-Actowl-Client"] = client;
    init.body = JSON.stringify(body);
  }
  const reply = await fetch(path, init);
  const data = await reply.json().catch(() => ({ error: reply.statusText }));
  if (!reply.ok) throw new Error(data.error || reply.statusText);
  return data;
}

function el(name, attrs, parent) {
  const node = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
  if (parent) parent.appendChild(node);
  return node;
}

function setStatus(text, isError) {
  const s = document.getElementById("status");
  s.textContent = text;
  s.className = isError ? "error" : "";
}

function computeBounds(scene) {
  const xs = [], ys = [];
  for (const a of scene.areas || []) { xs.push(a.box[0], a.box[2]); ys.push(a.box[1], a.box[3]); }
  for (const f of scene.furniture || []) { xs.push(f.x); ys.push(f.y); }
  for (const o of scene.objects) { xs.push(o.x); ys.push(o.y); }
  const pad = 0.6;
  return { xmin: Math.min(...xs) - pad, xmax: Math.max(...xs) + pad, ymin: Math.min(...ys) - pad, ymax: Math.max(...ys) + pad };
}

// Map coordinates: x to the right, y up (the SVG's y axis points down).
const X = (x) => x - state.bounds.xmin;
const Y = (y) => state.bounds.ymax - y;

function best(probabilities) {
  let owner = null, p = -1;
  for (const [k, v] of Object.entries(probabilities)) if (v > p) { owner = k; p = v; }
  return [owner, p];
}

function drawMap() {
  const scene = state.scene, svg = document.getElementById("map");
  const b = state.bounds;
  svg.setAttribute("viewBox", `0 0 ${b.xmax - b.xmin} ${b.ymax - b.ymin}`);
  svg.replaceChildren();
  // Label places come from the server (mapplot.label_layout: no overlaps, none off the map);
  // an object added since the page loaded gets the default place to its right.
  const labels = state.labels || { areas: {}, objects: {}, furniture: {} };
  const at = (box, x, y) => (box ? { x: X(box[0]), y: Y(box[1]) } : { x: X(x) + 0.25, y: Y(y) - 0.15 });
  for (const a of scene.areas || []) {
    el("rect", { class: "area", x: X(a.box[0]), y: Y(a.box[3]), width: a.box[2] - a.box[0], height: a.box[3] - a.box[1] }, svg);
    const t = el("text", { class: "area-label", ...at(labels.areas[a.name], a.box[0] - 0.1, a.box[3] - 0.5) }, svg);
    t.textContent = a.name.replace(/_/g, " ");
  }
  for (const f of scene.furniture || []) {
    el("rect", { class: "furniture", x: X(f.x) - 0.15, y: Y(f.y) - 0.15, width: 0.3, height: 0.3 }, svg);
    const t = el("text", { class: "furniture-label", ...at(labels.furniture[f.name], f.x, f.y) }, svg);
    t.textContent = f.name;
  }
  const q = state.question && state.question.object;
  for (const o of scene.objects) {
    const belief = state.ownership[o.id];
    const [owner, p] = belief ? best(belief.probabilities) : ["shared", 0];
    const c = el("circle", {
      id: "marker-" + o.id, class: "marker", cx: X(o.x), cy: Y(o.y), r: 0.2,
      fill: state.colors[owner] || "#555555", "fill-opacity": (0.15 + 0.85 * p).toFixed(3),
      "data-object": o.id, "data-owner": owner, "data-confidence": p.toFixed(3),
    }, svg);
    const title = el("title", {}, c);
    const probs = belief ? Object.entries(belief.probabilities).map(([k, v]) => `${k} ${v.toFixed(2)}`).join(", ") : "";
    title.textContent = `${o.id} (${o.class}${o.color ? ", " + o.color : ""}): ${probs}`;
    const t = el("text", { class: "marker-label", ...at(labels.objects[o.id], o.x, o.y) }, svg);
    t.textContent = o.id;
    if (o.id === q) el("circle", { class: "ring question", cx: X(o.x), cy: Y(o.y), r: 0.35 }, svg);
    if (o.id === state.highlight) el("circle", { id: "highlight", class: "ring", cx: X(o.x), cy: Y(o.y), r: 0.45 }, svg);
  }
}

function drawLegend() {
  const legend = document.getElementById("legend");
  legend.replaceChildren();
  for (const [owner, color] of Object.entries(state.colors)) {
    const span = document.createElement("span");
    const dot = document.createElement("i");
    dot.style.background = color;
    span.append(dot, owner);
    legend.appendChild(span);
  }
  const note = document.createElement("span");
  note.textContent = "(opacity = confidence)";
  legend.appendChild(note);
}

function fillSelect(id, names) {
  const select = document.getElementById(id);
  select.replaceChildren();
  for (const n of names) {
    const opt = document.createElement("option");
    opt.value = n; opt.textContent = n;
    select.appendChild(opt);
  }
}

function showQuestion() {
  const q = state.question, text = document.getElementById("question-text");
  const disabled = !q || q.done;
  text.textContent = disabled ? (q ? q.message + " Done." : "…") : q.text;
  text.dataset.object = disabled ? "" : q.object;
  for (const id of ["answer-button", "skip-button", "answer-text"]) document.getElementById(id).disabled = disabled;
  showChoices(disabled ? null : q);
}

function describeEvent(e) {
  const when = (e.time || "").replace("T", " ").replace(/\.\d+Z$/, "");
  if (e.kind === "answer") return `${when} ${e.object}: "${e.text}" (${e.responder || "?"}) → ${e.owner} [${e.effect}]`;
  if (e.kind === "undo") return `${when} undo #${e.undoes} (${e.object})`;
  if (e.kind === "skip") return `${when} ${e.object}: skipped`;
  if (e.kind === "reply") return `${when} ${e.objects.join(", ")}: ${e.question_kind} "${e.text || JSON.stringify(e.reply)}" (${e.responder || "?"}) → ${e.owner}'s: ${e.named.join(", ") || "–"}; not: ${e.denied.join(", ") || "–"} [${e.effect}]`;
  return `${when} ${e.kind} ${e.object || ""}`;
}

async function refreshLog() {
  const data = await api("api/log");
  const log = document.getElementById("log");
  log.replaceChildren();
  for (const e of data.events.slice().reverse()) {
    const li = document.createElement("li");
    li.textContent = describeEvent(e);
    log.appendChild(li);
  }
}

async function refresh() {
  const [own, q] = await Promise.all([api("api/ownership"), api("api/question")]);
  state.ownership = Object.fromEntries(own.objects.map((o) => [o.id, o]));
  state.question = q;
  showQuestion();
  drawMap();
  await refreshLog();
}

function useScene(scene) {
  state.scene = scene;
  state.colors = scene.colors;
  state.bounds = computeBounds(scene);
  document.getElementById("scene-name").textContent = scene.name;
  fillSelect("responder", scene.owners);
  fillSelect("speaker", scene.owners);
  drawLegend();
}

async function init() {
  try {
    // The server inlines the first state (and has already drawn the map and the question):
    // take it over without waiting for a request.
    const inline = document.getElementById("initial-state");
    if (inline) {
      const first = JSON.parse(inline.textContent);
      useScene(first.scene);
      state.labels = first.labels;
      state.ownership = Object.fromEntries(first.ownership.objects.map((o) => [o.id, o]));
      state.question = first.question;
      showQuestion();
      drawMap();
      await refreshLog();
    } else {
      useScene(await api("api/scene"));
      await refresh();
    }
    setStatus("ready");
  } catch (err) {
    setStatus(err.message, true);
  }
}

let clarifying = null;  // the question an answer raised ("Who is your dad: ...?"), awaiting a reply
let confirming = null;  // "So it's Mei's?": an owner understood with too little confidence, not stored yet
document.getElementById("answer-form").addEventListener("submit", async (ev) => {
  ev.preventDefault();
  const input = document.getElementById("answer-text");
  const q = state.question;
  if (!q || q.done || !input.value.trim()) return;
  try {
    if (!clarifying && !confirming && q.kind && q.kind !== "whose") { await sendReply(q, { text: input.value }); input.value = ""; return; }
    const r = confirming
      ? await api("api/confirm", { text: input.value })
      : clarifying
        ? await api("api/clarify", { text: input.value })
        : await api("api/answer", { object: q.object, text: input.value, responder: document.getElementById("responder").value });
    const said = { tell: `understood: ${r.owner} (confidence ${(r.confidence ?? 0).toFixed(2)})`, skip: "understood: you don't know — skipped", none: `not understood (${r.reason}); please try again` };
    clarifying = r.clarification || null;
    confirming = r.confirm || null;
    let words = `${r.object}: ${said[r.effect]}`;
    if (r.confirmed === false) words = `${r.object}: not stored; it will be asked again`;
    if (r.suggest) words += ` — ${r.suggest} may know: ask ${r.suggest}`;
    document.getElementById("understood").textContent = confirming
      ? `${confirming.question} (yes or no)`
      : clarifying ? clarifying.question : words;
    input.value = "";
    await refresh();
    setStatus(confirming ? "please confirm above" : clarifying ? "please answer the question above"
      : r.confirmed === false ? "not stored" : "answer saved");
  } catch (err) { setStatus(err.message, true); }
});

document.getElementById("skip-button").addEventListener("click", async () => {
  const q = state.question;
  if (!q || q.done) return;
  try { await api("api/skip", { object: q.object }); await refresh(); setStatus(`skipped ${q.object}`); }
  catch (err) { setStatus(err.message, true); }
});

document.getElementById("undo-button").addEventListener("click", async () => {
  try { const r = await api("api/undo", {}); await refresh(); setStatus(`undid the answer about ${r.object}`); }
  catch (err) { setStatus(err.message, true); }
});

// -- questions of other kinds (docs/kinds.md): "Is this Mei's?", "the same owner as that
// one?", "which of these are yours?" — answered with buttons, a subset or words (api/reply)
function showChoices(q) {
  const box = document.getElementById("reply-choices");
  box.replaceChildren();
  box.hidden = !q || !q.kind || q.kind === "whose";
  if (box.hidden) return;
  if (q.responder) document.getElementById("responder").value = q.responder;
  const button = (label, reply) => {
    const b = document.createElement("button");
    b.type = "button"; b.className = "reply"; b.textContent = label;
    box.appendChild(b);
    b.addEventListener("click", () => sendReply(q, { reply: reply() }));
  };
  if (q.kind === "confirm-owner") { button("Yes", () => "yes"); button("No", () => "no"); }
  else if (q.kind === "same-owner") { button("Same", () => "same"); button("Different", () => "different"); }
  else {
    for (const id of q.objects) {
      const label = document.createElement("label");
      const tick = document.createElement("input");
      tick.type = "checkbox"; tick.value = id; tick.className = "mine";
      label.append(tick, " " + id);
      box.appendChild(label);
    }
    button("These are mine", () => [...box.querySelectorAll("input.mine:checked")].map((t) => t.value));
  }
  button("I don't know", () => "unknown");
}

async function sendReply(q, answer) {
  try {
    const responder = q.kind === "which-mine" ? q.owner : document.getElementById("responder").value;
    const r = await api("api/reply", { kind: q.kind, objects: q.objects, owner: q.owner, reference: q.reference,
                                       responder, ...answer });
    const said = { tell: `${q.owner}'s: ${r.named.join(", ") || "none"}; not ${q.owner}'s: ${r.denied.join(", ") || "none"}`,
                   skip: "understood: you don't know — skipped", none: "not understood; please try again" };
    document.getElementById("understood").textContent = said[r.effect];
    await refresh();
    setStatus("reply saved");
  } catch (err) { setStatus(err.message, true); }
}

let pending = null;  // the last resolution awaiting a clarification answer
document.getElementById("instruction-form").addEventListener("submit", async (ev) => {
  ev.preventDefault();
  const input = document.getElementById("instruction-text");
  if (!input.value.trim()) return;
  const speaker = document.getElementById("speaker").value;
  const body = pending ? { text: pending.text, speaker: pending.speaker, answers: [...pending.answers, input.value] }
                       : { text: input.value, speaker };
  try {
    const r = await api("api/resolve", body);
    const out = document.getElementById("resolution");
    if (r.object) {
      state.highlight = r.object;
      const alt = r.alternatives.length ? `; runner-up ${r.alternatives[0].object} (${r.alternatives[0].probability.toFixed(2)})` : "";
      out.textContent = `→ ${r.object} (probability ${r.probability.toFixed(2)})${alt}`;
      out.dataset.object = r.object;
      pending = null;
    } else {
      state.highlight = null;
      out.textContent = r.clarification + " (type the answer and press Resolve)";
      out.dataset.object = "";
      pending = r.alternatives.length ? { text: body.text, speaker: body.speaker, answers: body.answers || [] } : null;
    }
    input.value = "";
    drawMap();
  } catch (err) { setStatus(err.message, true); }
});

init();
