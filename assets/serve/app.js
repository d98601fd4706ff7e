// The page of `warpreel serve`. Every control becomes a --set override (the same KEY=VALUE the
// command line takes), the server validates it with the scene loader and draws the picture.
// Requests go through lanes: one request in flight per lane and, when it returns, only the
// latest settings are asked for, so a slider dragged fast never builds a queue.
'use strict';

const $ = (id) => document.getElementById(id);
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

let scene = null;
const state = {
  frame: 0,
  panel: 0,
  still: null,            // {panel, stage} while one stage is shown as `warpreel stage` draws it
  overrides: new Map(),   // --set path -> value text, in the order they were first made
  format: 'png',          // Chromium takes ~3x longer to draw an SVG of 10k circles than to decode a PNG
  histogram: false,
};

/// One request at a time; a 503 (server busy) is retried with whatever is latest by then.
class Lane {
  constructor(name, onOk) {
    this.name = name;
    this.onOk = onOk;
    this.wanted = null;  // the URL of the latest settings
    this.last = null;    // the URL last answered
    this.busy = false;
  }
  ask(url) {
    this.wanted = url;
    if (!this.busy) this.pump();
  }
  /// The same URL means something new once the scene file has changed: ask it again.
  forget() {
    this.last = null;
  }
  async pump() {
    this.busy = true;
    document.body.classList.add(`busy-${this.name}`);
    while (this.wanted !== null && this.wanted !== this.last) {
      const url = this.wanted;
      const t0 = performance.now();
      let res;
      try {
        res = await fetch(url, { cache: 'no-store' });
      } catch (e) {
        this.last = url;
        setError(this.name, `the server does not answer (${e.message}); is warpreel serve still running?`);
        break;
      }
      if (res.status === 503) {
        await sleep(50);
        continue;
      }
      this.last = url;
      try {
        if (!res.ok) {
          const text = (await res.text()).trim() || `HTTP ${res.status}`;
          // An answer to settings already replaced would only flash an outdated message
          if (url === this.wanted) setError(this.name, text);
          continue;
        }
        await this.onOk(url, res, t0);
        if (url === this.wanted) setError(this.name, null);
      } catch (e) {
        setError(this.name, `${this.name}: ${e.message}`);
      }
    }
    this.busy = false;
    document.body.classList.remove(`busy-${this.name}`);
  }
}

// --- errors: one message at a time, the picture's first --------------------------------------

const errors = new Map();
function setError(lane, text) {
  if (text) errors.set(lane, text);
  else errors.delete(lane);
  const order = ['scene', 'picture', 'command', 'stats', 'histogram'];
  const shown = order.map((k) => errors.get(k)).find((t) => t);
  $('error').hidden = !shown;
  $('error').textContent = shown || '';
  $('picture').classList.toggle('stale', errors.has('picture'));
}

// --- numbers and sliders ----------------------------------------------------------------------

const kSteps = 1000;
const tidy = (v) => String(Number(Number(v).toPrecision(3)));
function toSlider(v, s) {
  const f = s.log ? Math.log(v / s.lo) / Math.log(s.hi / s.lo) : (v - s.lo) / (s.hi - s.lo);
  return Math.round(kSteps * Math.min(1, Math.max(0, f)));
}
function fromSlider(x, s) {
  const f = x / kSteps;
  return s.log ? s.lo * Math.pow(s.hi / s.lo, f) : s.lo + (s.hi - s.lo) * f;
}
function show(x) {
  if (x === null || x === undefined) return '—';
  if (Math.abs(x) >= 1e299) return x > 0 ? '∞' : '−∞';
  return String(Number(x.toPrecision(4)));
}

// --- the view's query -------------------------------------------------------------------------

function query() {
  const p = new URLSearchParams();
  for (const [path, value] of state.overrides) p.append('set', `${path}=${value}`);
  if (state.still) {
    if (state.still.panel) p.set('panel', state.still.panel + 1);
    p.set('stage', state.still.stage + 1);
  } else {
    if (state.panel) p.set('panel', state.panel + 1);
    p.set('frame', state.frame);
  }
  return p.toString();
}

function override(path, value) {
  if (value === null) state.overrides.delete(path);
  else state.overrides.set(path, value);
  update();
}

/// The stage panel p is on at frame f: the last whose span (transition, then hold) has begun.
function stageAt(p, f) {
  const t = f / scene.fps;
  let b = scene.panels[p].stages.length ? 0 : -1;  // -1: a chart panel, which has no stages
  scene.panels[p].stages.forEach((s, k) => {
    if (s.start <= t) b = k;
  });
  return b;
}
const currentStage = () => state.still || { panel: state.panel, stage: stageAt(state.panel, state.frame) };

// --- lanes ------------------------------------------------------------------------------------

async function showImage(img, res) {
  const blob = await res.blob();
  const url = URL.createObjectURL(blob);
  const old = img.src;
  // The element keeps showing the old picture until the new one is decoded
  img.src = url;
  await img.decode();
  if (old.startsWith('blob:')) URL.revokeObjectURL(old);
  return blob.size;
}

const serverTime = (res) => {
  const m = /dur=([0-9.]+)/.exec(res.headers.get('Server-Timing') || '');
  return m ? Number(m[1]) : null;
};

const pictureLane = new Lane('picture', async (url, res, t0) => {
  const img = $('picture');
  const bytes = await showImage(img, res);
  // From the request to the decoded picture on screen, the number the ~100 ms goal is about
  const ms = performance.now() - t0;
  img.dataset.url = url;
  img.dataset.version = String(Number(img.dataset.version || 0) + 1);
  img.dataset.ms = ms.toFixed(1);
  $('timing').textContent = `picture in ${Math.round(ms)} ms (${show(serverTime(res))} ms drawing on ` +
    `the server), ${(bytes / 1024).toFixed(0)} kB ${url.includes('.png?') ? 'PNG' : 'SVG'}`;
});

const histogramLane = new Lane('histogram', async (url, res) => {
  await showImage($('histogram'), res);
});

const commandLane = new Lane('command', async (url, res) => {
  const c = await res.json();
  $('command-render').textContent = c.render;
  $('command-still').textContent = c.still;
  $('command-still-what').textContent = state.still ? 'this stage alone (warpreel stage)' : 'this frame alone, as a PNG';
});

const statsLane = new Lane('stats', async (url, res) => {
  const s = await res.json();
  const p = $('p-value');
  p.textContent = s.p_value === null ? 'no p-value' : `p = ${show(s.p_value)}`;
  p.className = s.passed ? 'passed' : 'failed';
  const verdict = s.passed ? 'passes' : s.expected_to_fail ? 'fails, as expected of this warp' : 'fails';
  const rows = [
    ['stage', `${s.panel > 1 || scene.panels.length > 1 ? `panel ${s.panel}, ` : ''}${s.stage}: ${s.warp}`],
    ['parameters', s.params || '—'],
    ['samples', s.samples.toLocaleString('en')],
    ['cells (pooled)', `${s.cells} of ${s.resolution.reduce((a, b) => a * b, 1)}`],
    ['χ² statistic', show(s.statistic)],
    ['degrees of freedom', String(s.dof)],
    ['level', show(s.significance)],
    ['verdict', verdict],
  ];
  $('stats-reason').textContent = s.reason;
  const body = $('stats-table').tBodies[0];
  body.replaceChildren(...rows.map(([k, v]) => {
    const tr = document.createElement('tr');
    for (const text of [k, v]) {
      const td = document.createElement('td');
      td.textContent = text;
      tr.append(td);
    }
    return tr;
  }));
});

// --- controls ---------------------------------------------------------------------------------

/// A slider with a text box beside it; the box takes any text, which the server judges.
function numberControl(parent, { id, label, value, slider, path, hint }) {
  const row = document.createElement('div');
  row.className = 'control';
  row.classList.toggle('changed', state.overrides.has(path));
  const name = document.createElement('label');
  name.htmlFor = id;
  name.textContent = label;
  name.title = path;
  const range = document.createElement('input');
  range.type = 'range';
  range.id = id;
  range.min = 0;
  range.max = kSteps;
  range.step = 1;
  const box = document.createElement('input');
  box.type = 'text';
  box.id = `${id}-value`;
  box.size = 7;
  box.setAttribute('aria-label', label);
  const current = state.overrides.has(path) ? state.overrides.get(path) : String(value);
  box.value = current;
  if (Number.isFinite(Number(current))) range.value = toSlider(Number(current), slider);
  range.addEventListener('input', () => {
    const v = fromSlider(Number(range.value), slider);
    box.value = tidy(v);
    row.classList.add('changed');
    override(path, box.value);
  });
  box.addEventListener('change', () => {
    const text = box.value.trim();
    if (Number.isFinite(Number(text)) && text !== '') range.value = toSlider(Number(text), slider);
    row.classList.add('changed');
    override(path, text);
  });
  row.append(name, range, box);
  if (hint) {
    const h = document.createElement('div');
    h.className = 'hint';
    h.textContent = hint;
    row.append(h);
  }
  parent.append(row);
  return row;
}

function textControl(parent, { id, label, value, path, hint }) {
  const row = document.createElement('div');
  row.className = 'control';
  row.classList.toggle('changed', state.overrides.has(path));
  const name = document.createElement('label');
  name.htmlFor = id;
  name.textContent = label;
  name.title = path;
  const box = document.createElement('input');
  box.type = 'text';
  box.id = id;
  box.className = 'wide';
  box.value = state.overrides.has(path) ? state.overrides.get(path) : value;
  box.addEventListener('change', () => {
    row.classList.add('changed');
    override(path, box.value.trim());
  });
  row.append(name, box);
  if (hint) {
    const h = document.createElement('div');
    h.className = 'hint';
    h.textContent = hint;
    row.append(h);
  }
  parent.append(row);
}

let paramsFor = '';
function buildParams() {
  const { panel, stage } = currentStage();
  const key = `${panel}.${stage}`;
  if (key === paramsFor) return;
  paramsFor = key;
  const box = $('params');
  box.replaceChildren();
  if (stage < 0) {
    // A chart of estimates: its estimator's count and seed instead of warp parameters
    const chart = scene.panels[panel].chart;
    $('params-legend').textContent = `panel ${panel + 1}: a chart of estimates`;
    textControl(box, { id: 'chart-estimates', label: 'estimates', value: String(chart.estimates),
      path: `${chart.path}.estimates`, hint: 'M, the estimates in the histogram' });
    textControl(box, { id: 'chart-seed', label: 'seed', value: String(chart.seed),
      path: `${chart.path}.seed`, hint: 'of the estimator’s samples' });
    return;
  }
  const s = scene.panels[panel].stages[stage];
  $('params-legend').textContent = `${scene.panels.length > 1 ? `panel ${panel + 1}, ` : ''}stage ${stage + 1}: ${s.warp}`;
  if (s.params.length === 0) {
    const p = document.createElement('p');
    p.className = 'note';
    p.textContent = `${s.warp} has no parameters.`;
    box.append(p);
  }
  for (const spec of s.params) {
    const path = `${s.path}.${spec.name}`;
    const range = `${spec.min_open ? '(' : '['}${show(spec.min)}, ${show(spec.max)}${spec.max_open ? ')' : ']'}`;
    const hint = `${spec.doc}; valid ${range}${spec.keyframed ? '; keyframed: a value here replaces the keyframes' : ''}`;
    if (spec.vector) {
      textControl(box, { id: `param-${spec.name}`, label: spec.name, value: `[${spec.value.join(', ')}]`, path, hint });
    } else {
      numberControl(box, { id: `param-${spec.name}`, label: spec.name, value: spec.value, slider: spec.slider, path, hint });
    }
  }
}

function buildStages() {
  const nav = $('stages');
  nav.replaceChildren();
  scene.panels.forEach((panel, p) => {
    const row = document.createElement('div');
    row.className = 'stage-row';
    if (scene.panels.length > 1 || panel.chart) {
      const title = document.createElement('span');
      title.className = 'panel-title';
      title.textContent = (panel.title || `panel ${p + 1}`) + (panel.chart ? ' (a chart of estimates)' : '');
      row.append(title);
    }
    if (panel.chart) {
      const b = document.createElement('button');
      b.type = 'button';
      b.id = `panel-${p + 1}`;
      b.textContent = 'estimator';
      b.title = 'the controls of this chart';
      b.addEventListener('click', () => {
        state.panel = p;
        state.still = null;
        update();
      });
      row.append(b);
    }
    panel.stages.forEach((s, k) => {
      const b = document.createElement('button');
      b.type = 'button';
      b.id = `stage-${p + 1}-${k + 1}`;
      b.textContent = `${k + 1} · ${s.warp}`;
      b.title = `${s.label}\nshow this stage alone, as warpreel stage --stage ${k + 1} draws it`;
      b.addEventListener('click', () => {
        state.still = { panel: p, stage: k };
        state.panel = p;
        // The slider goes to the end of the stage's hold, so scrubbing carries on from there
        const end = Math.round((s.start + s.transition + s.hold) * scene.fps) - 1;
        state.frame = Math.max(0, Math.min(scene.frames - 1, end));
        $('time').value = state.frame;
        update();
      });
      row.append(b);
    });
    nav.append(row);
  });
}

function markStages() {
  const cur = currentStage();
  scene.panels.forEach((panel, p) => {
    if (panel.chart) $(`panel-${p + 1}`).classList.toggle('current', p === cur.panel);
  });
  scene.panels.forEach((panel, p) => panel.stages.forEach((s, k) => {
    const b = $(`stage-${p + 1}-${k + 1}`);
    const here = state.still ? state.still.panel === p && state.still.stage === k : k === stageAt(p, state.frame);
    b.classList.toggle('current', here && p === cur.panel);
    b.classList.toggle('still', !!state.still && here);
  }));
}

const countNow = () => Number(state.overrides.get('points.count') ?? scene.points.count);
const middleRow = () => Math.floor(Math.ceil(Math.sqrt(Math.max(1, countNow()))) / 2);

function buildPoints() {
  const count = state.overrides.get('points.count') ?? String(scene.points.count);
  const countSlider = { lo: 16, hi: scene.points.max_count, log: true };
  $('count').value = count;
  $('count-range').value = toSlider(Number(count) || 16, countSlider);
  $('count-range').oninput = () => {
    const v = fromSlider(Number($('count-range').value), countSlider);
    $('count').value = String(Number(Math.round(v).toPrecision(2)));
    setCount($('count').value);
  };
  $('count').onchange = () => setCount($('count').value.trim());
  const explicit = scene.points.pattern === 'explicit';
  $('count').disabled = $('count-range').disabled = explicit;
  $('seed').value = state.overrides.get('points.seed') ?? String(scene.points.seed);
  $('seed').onchange = () => override('points.seed', $('seed').value.trim());
  const pattern = $('pattern');
  pattern.replaceChildren(...scene.points.patterns
    .filter((name) => name !== 'explicit' || explicit)
    .map((name) => new Option(name, name)));
  pattern.value = state.overrides.get('points.pattern') ?? scene.points.pattern;
  pattern.onchange = () => override('points.pattern', pattern.value === scene.points.pattern ? null : pattern.value);
}

function setCount(text) {
  state.overrides.set('points.count', text);
  // A highlighted row must exist in the new grid of points
  if (state.overrides.has('highlight.row')) state.overrides.set('highlight.row', String(middleRow()));
  update();
}

function buildView() {
  const grid = $('grid-lines');
  grid.checked = state.overrides.has('view.grid_lines') ? state.overrides.get('view.grid_lines') === 'true' : scene.view.grid_lines;
  grid.onchange = () => override('view.grid_lines', grid.checked === scene.view.grid_lines ? null : String(grid.checked));
  const had = scene.highlight.ids > 0;
  const hl = $('highlights');
  hl.checked = state.overrides.has('highlight') ? false : state.overrides.has('highlight.row') || had;
  hl.onchange = () => {
    state.overrides.delete('highlight');
    state.overrides.delete('highlight.row');
    // The scene's own highlight comes back by dropping the override; a scene without one gets
    // its middle row of points
    if (hl.checked && !had) state.overrides.set('highlight.row', String(middleRow()));
    if (!hl.checked && had) state.overrides.set('highlight', '{}');
    update();
  };
  $('show-histogram').checked = state.histogram;
  $('show-histogram').onchange = () => {
    state.histogram = $('show-histogram').checked;
    update();
  };
  $('format').value = state.format;
  $('format').onchange = () => {
    state.format = $('format').value;
    update();
  };
}

function update() {
  const q = query();
  pictureLane.ask(`/api/frame.${state.format}?${q}`);
  commandLane.ask(`/api/command?${q}`);
  // A chart panel has no warp to test
  const testable = currentStage().stage >= 0;
  if (testable) statsLane.ask(`/api/stats?${q}`);
  else setError('stats', null);
  $('stats').hidden = !testable;
  if (state.histogram && testable) histogramLane.ask(`/api/histogram.${state.format}?${q}&w=1280&h=520`);
  else setError('histogram', null);
  $('histogram-box').hidden = !(state.histogram && testable);
  const t = state.frame / scene.fps;
  $('time-label').textContent = state.still
    ? `stage ${state.still.stage + 1} alone (as warpreel stage)`
    : `frame ${state.frame} / ${scene.frames - 1} · ${t.toFixed(2)} s`;
  buildParams();
  markStages();
}

// --- play, copy, reset ------------------------------------------------------------------------

let player = null;
function togglePlay() {
  if (player) {
    clearInterval(player);
    player = null;
    $('play').textContent = '▶';
    return;
  }
  state.still = null;
  $('play').textContent = '❚❚';
  player = setInterval(() => {
    // Playback slows down to the speed pictures arrive rather than skipping frames
    if (pictureLane.busy) return;
    state.frame = (state.frame + 1) % scene.frames;
    $('time').value = state.frame;
    update();
  }, 1000 / scene.fps);
}

async function copy(button) {
  const code = $(button.dataset.copy);
  try {
    await navigator.clipboard.writeText(code.textContent);
  } catch {
    const range = document.createRange();
    range.selectNodeContents(code);
    getSelection().removeAllRanges();
    getSelection().addRange(range);
    document.execCommand('copy');
  }
  button.textContent = 'copied';
  setTimeout(() => { button.textContent = 'copy'; }, 1200);
}

/// The scene as the server reads it now: title, time bar, and the controls built anew.
async function loadScene() {
  const res = await fetch('/api/scene', { cache: 'no-store' });
  if (!res.ok) {
    setError('scene', (await res.text()).trim());
    return false;
  }
  scene = await res.json();
  $('title').textContent = scene.title || scene.name;
  $('source').textContent = `${scene.source} · ${scene.points.count} points · ${scene.duration} s`;
  document.title = `${scene.name} · warpreel serve`;
  $('time').max = scene.frames - 1;
  state.frame = Math.min(state.frame, scene.frames - 1);
  $('time').value = state.frame;
  return true;
}

// --- edit, save, see: the page follows the scene file on disk ---------------------------------

let seenVersion = null;
async function watchFile() {
  try {
    const res = await fetch('/api/version', { cache: 'no-store' });
    if (res.ok) {
      const v = await res.json();
      if (seenVersion !== null && v.version !== seenVersion) {
        if (v.error) {
          // A broken edit: its message, and the last good picture stays
          setError('scene', v.error);
        } else if (await loadScene()) {
          setError('scene', null);
          paramsFor = '';
          state.panel = Math.min(state.panel, scene.panels.length - 1);
          state.still = null;
          buildStages();
          buildPoints();
          buildView();
          for (const lane of [pictureLane, commandLane, statsLane, histogramLane]) lane.forget();
          update();
          document.body.dataset.reloads = String(Number(document.body.dataset.reloads || 0) + 1);
        }
      }
      if (!v.error || seenVersion === null) seenVersion = v.version;
    }
  } catch {
    // The server is gone or busy; ask again
  }
  setTimeout(watchFile, 400);
}

async function start() {
  if (!(await loadScene())) return;
  $('time').addEventListener('input', () => {
    state.still = null;
    state.frame = Number($('time').value);
    update();
  });
  $('play').addEventListener('click', togglePlay);
  for (const b of document.querySelectorAll('[data-copy]')) b.addEventListener('click', () => copy(b));
  $('reset').addEventListener('click', () => {
    state.overrides.clear();
    paramsFor = '';
    buildPoints();
    buildView();
    update();
  });
  // The controls start on the first panel that has stages; points and their toggles mean nothing
  // to a scene of charts alone
  state.panel = Math.max(0, scene.panels.findIndex((p) => p.stages.length > 0));
  const points = scene.panels.some((p) => p.stages.length > 0);
  $('points').hidden = $('stage-toggles').hidden = !points;
  buildStages();
  buildPoints();
  buildView();
  update();
  document.body.dataset.ready = 'true';
  watchFile();
}

start().catch((e) => setError('scene', `the page could not start: ${e.message}`));
