// grove monitor: every agent's tree side by side, live from /events (Server-Sent Events, one
// JSON line of the run each), with a timing diagram, the non-state events, and a timeline.
'use strict';

const COLOURS = { inactive: '#8c564b', active: '#ff7f0e', working: '#2ca02c', done: '#1f77b4' };
const $ = (id) => document.getElementById(id);

// ---- the model: what the run is made of, and everything that happened ----
const M = {
  agents: [],            // names, in order
  nodes: new Map(),      // key ("1,0") -> {key, path, label, leaf, children: [keys]}
  order: [],             // keys, depth first
  events: [],            // every line, parsed
  history: new Map(),    // agent + '|' + key -> [[t, state], ...] (whole run, for the diagram)
  maxT: 0,
  finished: false,
  structureChanged: true,
};
const collapsed = new Set();
let cursor = 0;          // events shown (the slider)
let follow = true;
// `?at=N` opens the page at the N-th event (the timeline's place, as a link).
const openAt = (() => {
  const v = new URLSearchParams(location.search).get('at');
  const n = v === null ? NaN : Number(v);
  return Number.isInteger(n) && n >= 0 ? n : null;
})();
if (openAt !== null) follow = false;

const keyOf = (path) => path.join(',');
const isLeaf = (n) => n.leaf === true || (n.leaf === null && n.children.length === 0);

function addNode(path, label, leaf) {
  const key = keyOf(path);
  let n = M.nodes.get(key);
  if (n) {
    if (label && n.label === '?') { n.label = label; M.structureChanged = true; }
    if (leaf !== undefined) n.leaf = leaf;
    return n;
  }
  n = { key, path: path.slice(), label: label || '?', leaf: leaf === undefined ? null : leaf,
        children: [] };
  M.nodes.set(key, n);
  if (path.length > 0) {
    const parent = addNode(path.slice(0, -1), null, false);
    parent.leaf = false;
    parent.children.push(key);
    parent.children.sort((a, b) => M.nodes.get(a).path.at(-1) - M.nodes.get(b).path.at(-1));
  }
  M.structureChanged = true;
  return n;
}

function addAgent(name) {
  if (!M.agents.includes(name)) { M.agents.push(name); M.structureChanged = true; }
}

function rebuildOrder() {
  M.order = [];
  const walk = (key) => {
    const n = M.nodes.get(key);
    if (!n) return;
    M.order.push(key);
    n.children.forEach(walk);
  };
  walk('');
}

function ingest(ev) {
  M.events.push(ev);
  if (typeof ev.t === 'number' && ev.t > M.maxT) M.maxT = ev.t;
  if (typeof ev.agent === 'string') addAgent(ev.agent);
  if (Array.isArray(ev.path)) {
    const n = addNode(ev.path, ev.state !== undefined ? ev.node : null);
    if (ev.state !== undefined) {
      const h = ev.agent + '|' + n.key;
      if (!M.history.has(h)) M.history.set(h, []);
      M.history.get(h).push([ev.t, ev.state]);
    }
  }
}

// ---- the view: the run as it stood after the first `cursor` events ----
function emptyView() {
  return {
    applied: 0,
    state: new Map(),    // agent -> Map(key -> state)
    claims: new Map(),   // leaf key -> agent whose claim won
    holds: new Map(),    // HOLD leaf key -> agent holding
    committed: new Map(),// OR key -> [agents that committed it]
    doing: new Map(),    // agent -> leaf key it works on
    changed: new Set(),  // agent|key whose row must be redrawn
    all: true,           // every row must be redrawn
  };
}
let V = emptyView();

function apply(v, ev) {
  if (!Array.isArray(ev.path) || typeof ev.agent !== 'string') return;
  const key = keyOf(ev.path);
  if (ev.state !== undefined) {
    if (!v.state.has(ev.agent)) v.state.set(ev.agent, new Map());
    v.state.get(ev.agent).set(key, ev.state);
    v.changed.add(ev.agent + '|' + key);
    const n = M.nodes.get(key);
    if (n && isLeaf(n)) {
      if (ev.state === 'working') v.doing.set(ev.agent, key);
      else if (v.doing.get(ev.agent) === key) v.doing.delete(ev.agent);
      if (ev.state === 'done') v.holds.delete(key);
      if (ev.state === 'inactive' && v.claims.get(key) === ev.agent) v.claims.delete(key);
    }
  } else if (ev.event === 'claim') {
    if (ev.outcome === 'won') v.claims.set(key, ev.agent);
    else if (ev.outcome === 'committed') {
      if (!v.committed.has(key)) v.committed.set(key, []);
      const c = v.committed.get(key);
      if (!c.includes(ev.agent)) c.push(ev.agent);
    }
    v.changed.add(ev.agent + '|' + key);
  } else if (ev.event === 'step' && ev.step === 'hold') {
    v.holds.set(key, ev.agent);
  } else if (ev.event === 'resolution' && ev.resolution === 'robot_retry') {
    if (v.claims.get(key) === ev.agent) v.claims.delete(key);
  }
}

function seek(n) {
  if (n < V.applied) { V = emptyView(); }
  for (let i = V.applied; i < n; i++) apply(V, M.events[i]);
  V.applied = n;
  cursor = n;
}

// ---- the trees ----
const rows = new Map();  // agent|key -> row element
const items = new Map(); // agent|key -> li element

function buildTrees() {
  rebuildOrder();
  const box = $('trees');
  box.textContent = '';
  rows.clear();
  items.clear();
  for (const agent of M.agents) {
    const col = document.createElement('div');
    col.className = 'agent';
    col.setAttribute('data-agent', agent);
    const h = document.createElement('h3');
    h.textContent = agent;
    const doing = document.createElement('div');
    doing.className = 'doing';
    col.append(h, doing);
    const ul = document.createElement('ul');
    ul.className = 'tree';
    const root = M.nodes.get('');
    if (root) ul.append(nodeItem(agent, root));
    col.append(ul);
    box.append(col);
  }
  V.all = true;
}

function nodeItem(agent, n) {
  const li = document.createElement('li');
  if (collapsed.has(n.key)) li.className = 'collapsed';
  const row = document.createElement('div');
  row.className = 'row';
  row.setAttribute('data-agent', agent);
  row.setAttribute('data-path', n.key);
  row.setAttribute('data-state', 'none');
  const tg = document.createElement('button');
  tg.className = 'tg';
  tg.type = 'button';
  if (n.children.length) {
    tg.textContent = collapsed.has(n.key) ? '\u25b8' : '\u25be';
    tg.addEventListener('click', () => toggle(n.key));
  }
  const sw = document.createElement('span');
  sw.className = 'sw';
  const lb = document.createElement('span');
  lb.className = 'lb';
  lb.textContent = n.label;
  const tag = document.createElement('span');
  tag.className = 'tag';
  row.append(tg, sw, lb, tag);
  li.append(row);
  if (n.children.length) {
    const ul = document.createElement('ul');
    for (const c of n.children) ul.append(nodeItem(agent, M.nodes.get(c)));
    li.append(ul);
  }
  rows.set(agent + '|' + n.key, row);
  items.set(agent + '|' + n.key, li);
  return li;
}

function toggle(key, to) {
  const fold = to === undefined ? !collapsed.has(key) : to;
  if (fold) collapsed.add(key); else collapsed.delete(key);
  for (const agent of M.agents) {
    const li = items.get(agent + '|' + key);
    if (!li) continue;
    li.classList.toggle('collapsed', fold);
    li.firstChild.firstChild.textContent = fold ? '\u25b8' : '\u25be';
  }
  timingDirty = true;
  schedule();
}

// The branch each OR committed to: the child holding a leaf some agent works on or finished.
function orBranches() {
  const out = new Map();
  for (const [, states] of V.state) {
    for (const [key, st] of states) {
      if (st !== 'working' && st !== 'done') continue;
      const n = M.nodes.get(key);
      if (!n || !isLeaf(n)) continue;
      for (let d = n.path.length; d > 0; d--) {
        const pk = keyOf(n.path.slice(0, d - 1));
        const p = M.nodes.get(pk);
        if (p && p.label === 'OR' && !out.has(pk)) out.set(pk, n.path[d - 1]);
      }
    }
  }
  return out;
}

let shownTags = new Map(); // agent|key -> tag text shown

function renderTrees() {
  const branches = orBranches();
  const tags = new Map();
  for (const [key, agent] of V.claims) {
    for (const a of M.agents) tags.set(a + '|' + key, ['claimed by ' + agent, 'tag']);
  }
  for (const [key, agent] of V.holds) {
    for (const a of M.agents) tags.set(a + '|' + key, [agent + ' holds', 'tag hold']);
  }
  const pruned = new Set();
  for (const [key, branch] of branches) {
    const by = V.committed.get(key) || [];
    for (const a of M.agents) {
      tags.set(a + '|' + key, ['branch ' + branch + ' committed' +
        (by.length ? ' (' + by.join(', ') + ')' : ''), 'tag or']);
    }
    const n = M.nodes.get(key);
    n.children.forEach((c, i) => { if (i !== branch) pruned.add(c); });
  }
  const all = V.all;
  for (const agent of M.agents) {
    const states = V.state.get(agent) || new Map();
    for (const key of M.order) {
      const id = agent + '|' + key;
      const row = rows.get(id);
      if (!row) continue;
      if (all || V.changed.has(id)) {
        const st = states.get(key) || 'none';
        if (row.getAttribute('data-state') !== st) row.setAttribute('data-state', st);
      }
      const tag = tags.get(id);
      const text = tag ? tag[0] : '';
      if ((shownTags.get(id) || '') !== text) {
        const el = row.lastChild;
        el.textContent = text;
        el.className = tag ? tag[1] : 'tag';
      }
      const isPruned = pruned.has(key);
      if (row.classList.contains('pruned') !== isPruned) row.classList.toggle('pruned', isPruned);
    }
  }
  // A pruned branch dims its whole subtree.
  shownTags = new Map([...tags].map(([k, v]) => [k, v[0]]));
  for (const col of $('trees').children) {
    const agent = col.getAttribute('data-agent');
    const key = V.doing.get(agent);
    const hold = [...V.holds].find(([, a]) => a === agent);
    let text = key !== undefined && M.nodes.get(key) ? 'working on ' + M.nodes.get(key).label : 'idle';
    if (hold) text = 'holding for ' + M.nodes.get(hold[0]).label;
    col.children[1].textContent = text;
  }
  V.changed.clear();
  V.all = false;
}

// ---- the timing diagram: a row per visible node, a lane per agent ----
let timingDirty = true;
const LANE = 5, GAP = 4, LABEL = 230, PAD = 20;

function visibleKeys() {
  const out = [];
  const walk = (key) => {
    const n = M.nodes.get(key);
    if (!n) return;
    out.push(key);
    if (!collapsed.has(key)) n.children.forEach(walk);
  };
  walk('');
  return out;
}

function renderTiming() {
  const c = $('timing');
  const keys = visibleKeys();
  const lanes = Math.max(1, M.agents.length);
  // Lanes thin out on very tall diagrams, which stay within what a canvas can hold.
  const lane = Math.max(1, Math.min(LANE, Math.floor((30000 / Math.max(1, keys.length) - GAP) / lanes)));
  const rowH = lanes * lane + GAP;
  const width = Math.max(600, $('timing-wrap').clientWidth - 4);
  const height = PAD + keys.length * rowH + 4;
  if (c.width !== width) c.width = width;
  if (c.height !== height) c.height = height;
  const g = c.getContext('2d');
  g.clearRect(0, 0, width, height);
  const span = Math.max(M.maxT, 1e-9);
  const x = (t) => LABEL + (width - LABEL - 10) * (t / span);
  const now = cursor > 0 ? M.events[cursor - 1].t : 0;
  g.font = '11px Menlo, Consolas, monospace';
  g.fillStyle = '#555';
  g.textBaseline = 'middle';
  // time axis
  const step = niceStep(span / 8);
  for (let t = 0; t <= span + 1e-9; t += step) {
    g.fillStyle = '#e4e4e4';
    g.fillRect(Math.round(x(t)), PAD - 4, 1, height);
    g.fillStyle = '#555';
    g.fillText(t.toFixed(step < 1 ? 1 : 0) + ' s', x(t) + 2, 8);
  }
  keys.forEach((key, i) => {
    const n = M.nodes.get(key);
    const y = PAD + i * rowH;
    g.fillStyle = '#333';
    const label = '  '.repeat(n.path.length) + n.label;
    if (rowH >= 9) { // too thin rows go without labels
      g.fillText(label.length > 32 ? label.slice(0, 31) + '\u2026' : label, 4, y + rowH / 2 - 1);
    }
    M.agents.forEach((agent, a) => {
      const h = M.history.get(agent + '|' + key);
      if (!h) return;
      for (let j = 0; j < h.length; j++) {
        const t0 = h[j][0];
        if (t0 > now) break;
        const t1 = Math.min(j + 1 < h.length ? h[j + 1][0] : now, now);
        g.fillStyle = COLOURS[h[j][1]] || '#999';
        const x0 = x(t0);
        g.fillRect(x0, y + a * lane, Math.max(1, x(t1) - x0), Math.max(1, lane - 1));
      }
    });
  });
  g.fillStyle = '#d62728';
  g.fillRect(Math.round(x(now)), PAD - 4, 1, height);
  timingDirty = false;
}

function niceStep(raw) {
  const p = Math.pow(10, Math.floor(Math.log10(Math.max(raw, 1e-6))));
  for (const m of [1, 2, 5, 10]) if (raw <= m * p) return m * p;
  return 10 * p;
}

// ---- the log of events that are not state changes ----
const NAMED = {
  issue: (e) => 'issue: ' + e.issue,
  resolution: (e) => 'resolution: ' + e.resolution,
  say: (e) => 'says "' + e.text + '"',
  hear: (e) => 'hears "' + e.text + '"',
  collision: () => 'collision: went for the same leaf as the person',
  intent: (e) => 'intent: going for ' + e.object,
  grasp_failed: () => 'grasp failed',
  behaviour_failed: (e) => 'behaviour failed: ' + (e.reason || ''),
  claim: (e) => 'claim ' + e.outcome,
  step: (e) => 'step ' + e.step,
};
let logShown = -1, logSteps = false;

function renderLog() {
  const steps = $('show-steps').checked;
  if (logShown === cursor && logSteps === steps) return;
  logShown = cursor;
  logSteps = steps;
  const lines = [];
  for (let i = cursor - 1; i >= 0 && lines.length < 400; i--) {
    const e = M.events[i];
    if (e.state !== undefined) continue;
    if (!steps && e.event === 'step') continue;
    lines.push(e);
  }
  lines.reverse();
  const log = $('log');
  log.textContent = '';
  for (const e of lines) {
    const d = document.createElement('div');
    d.className = String(e.event || 'other');
    const where = Array.isArray(e.path) ? ' [' + keyOf(e.path) + ']' : '';
    const what = NAMED[e.event] ? NAMED[e.event](e)
      : Object.entries(e).filter(([k]) => !['t', 'agent', 'path'].includes(k))
        .map(([k, v]) => k + '=' + JSON.stringify(v)).join(' ');
    const t = typeof e.t === 'number' ? e.t.toFixed(2).padStart(8) : '';
    d.textContent = t + ' ' + (e.agent || '') + where + '  ' + what;
    log.append(d);
  }
  log.scrollTop = log.scrollHeight;
}

// ---- the frame: redraw what changed, at most ~30 times a second ----
let pending = false;
function schedule() {
  if (!pending) { pending = true; setTimeout(frame, 30); }
}

function frame() {
  pending = false;
  if (M.structureChanged) {
    M.structureChanged = false;
    buildTrees();
    timingDirty = true;
  }
  if (follow) seek(M.events.length);
  else if (openAt !== null && !touched) seek(Math.min(openAt, M.events.length));
  const s = $('slider');
  s.max = String(M.events.length);
  s.value = String(cursor);
  renderTrees();
  renderTiming();
  renderLog();
  const t = cursor > 0 ? M.events[cursor - 1].t : 0;
  $('status').textContent = (M.finished ? 'finished' : 'live') + ' \u2014 event ' + cursor +
    ' of ' + M.events.length + ', t = ' + t.toFixed(2) + ' s of ' + M.maxT.toFixed(2) + ' s';
  document.body.setAttribute('data-events', String(M.events.length));
  document.body.setAttribute('data-shown', String(cursor));
  document.body.setAttribute('data-finished', String(M.finished));
}

// ---- controls ----
let player = null;
let touched = false; // the slider or player has moved since the page opened
function stopPlay() { if (player) { clearInterval(player); player = null; $('play').textContent = '\u25b6 play'; } }

function wire() {
  $('slider').addEventListener('input', (e) => {
    stopPlay();
    touched = true;
    const n = Number(e.target.value);
    follow = n >= M.events.length;
    $('follow').checked = follow;
    seek(n);
    schedule();
  });
  $('follow').addEventListener('change', (e) => {
    follow = e.target.checked;
    touched = true;
    stopPlay();
    schedule();
  });
  $('show-steps').addEventListener('change', schedule);
  $('expand').addEventListener('click', () => { for (const k of [...collapsed]) toggle(k, false); });
  $('collapse').addEventListener('click', () => {
    for (const [k, n] of M.nodes) if (k !== '' && n.children.length) toggle(k, true);
  });
  $('play').addEventListener('click', () => {
    if (player) { stopPlay(); return; }
    touched = true;
    follow = false;
    $('follow').checked = false;
    if (cursor >= M.events.length) seek(0);
    let t = cursor > 0 ? M.events[cursor - 1].t : 0;
    const dt = Math.max(M.maxT, 1) / 300; // the whole run in about 10 s
    $('play').textContent = '\u275a\u275a pause';
    player = setInterval(() => {
      t += dt;
      let n = cursor;
      while (n < M.events.length && M.events[n].t <= t) n++;
      seek(n);
      if (n >= M.events.length) stopPlay();
      schedule();
    }, 33);
  });
  window.addEventListener('resize', () => { timingDirty = true; schedule(); });
}

// ---- start: the tree and team, then the stream ----
async function start() {
  wire();
  try {
    const meta = await (await fetch('/meta')).json();
    $('title').textContent = meta.title || '';
    $('task').textContent = meta.tree || '';
    document.title = 'grove monitor \u2014 ' + (meta.title || '');
    (meta.agents || []).forEach(addAgent);
    for (const n of meta.nodes || []) addNode(n.path, n.label, n.leaf);
    // Large trees open folded below the second level; any node can be unfolded.
    if ((meta.nodes || []).length > 300) {
      for (const [k, n] of M.nodes) if (n.path.length >= 2 && n.children.length) collapsed.add(k);
    }
  } catch (e) {
    $('status').textContent = 'no /meta: ' + e;
  }
  schedule();
  const es = new EventSource('/events');
  es.onmessage = (m) => {
    try { ingest(JSON.parse(m.data)); } catch (e) { return; }
    schedule();
  };
  es.addEventListener('end', () => { M.finished = true; es.close(); schedule(); });
  es.onerror = () => { if (!M.finished) $('status').textContent = 'reconnecting\u2026'; };
}

start();
