// Scrolling plots on plain canvases: tip force vs gap with the force curve traced, felt force vs time and observed
// energy vs time. Live: the last kWindow_s of frames; scrub: the whole run (the server's downsampled series) with
// the cursor's frame marked.
'use strict';

const kWindow_s = 20;     // s of history in the live time plots
const kMaxHistory = 4000; // frames kept for the live plots

// The SI prefix and its factor for values up to `magnitude`: [1e9, 'n'] for 3e-9.
function siPrefix(magnitude) {
  const prefixes = [[1e15, 'f'], [1e12, 'p'], [1e9, 'n'], [1e6, 'µ'], [1e3, 'm'], [1, ''], [1e-3, 'k']];
  for (const [factor, prefix] of prefixes) if (magnitude * factor < 999.5) return [factor, prefix];
  return [1e-3, 'k'];
}

function niceTicks(lo, hi, count) {
  const span = hi - lo || 1;
  const raw = span / count;
  const power = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw);
  const ticks = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) ticks.push(t);
  return ticks;
}

class Plot {
  constructor(canvasId, xName, xUnit, yName, yUnit) {
    this.canvas = document.getElementById(canvasId);
    Object.assign(this, {xName, xUnit, yName, yUnit});
  }

  // traces: [{x: [], y: [], color, width}]; marker: {x, y} drawn as a dot; cursorX: a vertical line.
  draw(traces, marker, cursorX) {
    const c = this.canvas;
    const ratio = window.devicePixelRatio || 1;
    const width = c.clientWidth, height = c.clientHeight;
    if (c.width !== width * ratio || c.height !== height * ratio) {
      c.width = width * ratio;
      c.height = height * ratio;
    }
    const g = c.getContext('2d', {willReadFrequently: true});  // a CPU canvas: no GPU raster per plot
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, width, height);
    let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
    for (const t of traces) {
      for (let i = 0; i < t.x.length; ++i) {
        const x = t.x[i], y = t.y[i];
        if (x === null || y === null || !Number.isFinite(x) || !Number.isFinite(y)) continue;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      }
    }
    const left = 58, right = 10, top = 18, bottom = 30;
    g.fillStyle = '#8b949e';
    g.font = '11px system-ui, sans-serif';
    if (!Number.isFinite(x0)) {
      g.fillText('waiting for frames', left, top + 20);
      return;
    }
    if (x1 === x0) { x0 -= 1e-12; x1 += 1e-12; }
    if (y1 === y0) { y0 -= Math.abs(y0) * 0.1 + 1e-15; y1 += Math.abs(y1) * 0.1 + 1e-15; }
    const padY = (y1 - y0) * 0.06;
    y0 -= padY; y1 += padY;
    const [xf, xp] = siPrefix(Math.max(Math.abs(x0), Math.abs(x1)));
    const [yf, yp] = siPrefix(Math.max(Math.abs(y0), Math.abs(y1)));
    const px = (x) => left + (x - x0) / (x1 - x0) * (width - left - right);
    const py = (y) => top + (y1 - y) / (y1 - y0) * (height - top - bottom);

    g.strokeStyle = '#30363d';
    g.lineWidth = 1;
    g.textAlign = 'center';
    for (const t of niceTicks(x0 * xf, x1 * xf, 5)) {
      const X = px(t / xf);
      g.beginPath(); g.moveTo(X, top); g.lineTo(X, height - bottom); g.stroke();
      g.fillText(String(Number(t.toPrecision(6))), X, height - bottom + 13);
    }
    g.textAlign = 'right';
    for (const t of niceTicks(y0 * yf, y1 * yf, 4)) {
      const Y = py(t / yf);
      g.beginPath(); g.moveTo(left, Y); g.lineTo(width - right, Y); g.stroke();
      g.fillText(String(Number(t.toPrecision(6))), left - 4, Y + 4);
    }
    if (y0 < 0 && y1 > 0) {
      g.strokeStyle = '#58606b';
      g.beginPath(); g.moveTo(left, py(0)); g.lineTo(width - right, py(0)); g.stroke();
    }
    g.textAlign = 'center';
    g.fillText(this.xName + ' (' + xp + this.xUnit + ')', left + (width - left - right) / 2, height - 3);
    g.textAlign = 'left';
    g.fillText(this.yName + ' (' + yp + this.yUnit + ')', 4, 11);

    for (const t of traces) {
      g.strokeStyle = t.color;
      g.lineWidth = t.width || 1.5;
      g.beginPath();
      let pen = false;
      for (let i = 0; i < t.x.length; ++i) {
        const x = t.x[i], y = t.y[i];
        if (x === null || y === null || !Number.isFinite(x) || !Number.isFinite(y)) { pen = false; continue; }
        if (pen) g.lineTo(px(x), py(y)); else g.moveTo(px(x), py(y));
        pen = true;
      }
      g.stroke();
    }
    if (cursorX !== undefined) {
      g.strokeStyle = '#e3b341';
      g.beginPath(); g.moveTo(px(cursorX), top); g.lineTo(px(cursorX), height - bottom); g.stroke();
    }
    if (marker && Number.isFinite(marker.x) && Number.isFinite(marker.y)) {
      g.fillStyle = '#ff7b72';
      g.beginPath(); g.arc(px(marker.x), py(marker.y), 4, 0, 2 * Math.PI); g.fill();
    }
  }
}

const plots = {
  forceGap: null, felt: null, energy: null,
  series: null,   // scrub: the run's series from the hello
  feltAxis: 2,    // the felt force's axis plotted
  history: {time: [], gap: [], tip: [], felt: [], energy: []},  // live frames
};

// The range of a series.
function spread(values) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) if (v !== null && Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  return hi > lo ? hi - lo : 0;
}

// On hello: live history starts empty; a run's series is the server's, the felt force along z, or along the lateral
// axis that varies more where z does not vary (a pushing run).
function resetHistory(hello) {
  plots.history = {time: [], gap: [], tip: [], felt: [], energy: []};
  plots.feltAxis = 2;
  if (hello.mode === 'scrub') {
    const s = hello.run.series;
    const felt = [s.felt_force_x_N, s.felt_force_y_N, s.felt_force_z_N];
    const spreads = felt.map(spread);
    if (spreads[2] === 0) plots.feltAxis = spreads[0] >= spreads[1] ? 0 : 1;
    plots.series = {time: s.time_s, gap: s.gap_m, tip: s.tip_force_z_N, felt: felt[plots.feltAxis],
      energy: s.energy_observed_z_J};
  }
  plots.felt.yName = 'felt force ' + 'xyz'[plots.feltAxis];
}

function recordFrame(f) {
  if (!view.hello || view.hello.mode !== 'live') return;
  const h = plots.history;
  h.time.push(f.time_s); h.gap.push(f.gap_m); h.tip.push(f.tip_force_N[2]);
  h.felt.push(f.felt_force_N[2]); h.energy.push(f.energy_observed_J[2]);
  const old = h.time.length - kMaxHistory;
  const stale = h.time.findIndex((t) => t >= f.time_s - kWindow_s);
  const drop = Math.max(old, stale);
  if (drop > 0) for (const key of Object.keys(h)) h[key].splice(0, drop);
}

// The part of a scrub series up to time t.
function upTo(series, times, t) {
  let n = 0;
  while (n < times.length && times[n] <= t) ++n;
  return series.slice(0, n);
}

function drawPlots(f) {
  const live = view.hello.mode === 'live';
  const source = live ? plots.history : plots.series;
  const marker = {x: f.gap_m, y: f.tip_force_N[2]};
  const traces = [];
  if (live) {
    traces.push({x: source.gap, y: source.tip, color: '#5fb3ff'});
  } else {
    traces.push({x: source.gap, y: source.tip, color: '#3a4a5e'});  // the whole run's force curve
    traces.push({x: upTo(source.gap, source.time, f.time_s), y: upTo(source.tip, source.time, f.time_s),
      color: '#5fb3ff'});  // traced so far
  }
  plots.forceGap.draw(traces, marker);
  const cursor = live ? undefined : f.time_s;
  plots.felt.draw([{x: source.time, y: source.felt, color: '#7fd67f'}],
      {x: f.time_s, y: f.felt_force_N[plots.feltAxis]}, cursor);
  plots.energy.draw([{x: source.time, y: source.energy, color: '#d2a8ff'}],
      {x: f.time_s, y: f.energy_observed_J[2]}, cursor);
}

window.addEventListener('load', () => {
  plots.forceGap = new Plot('plot-force-gap', 'gap', 'm', 'tip force', 'N');
  plots.felt = new Plot('plot-felt', 'time', 's', 'felt force', 'N');
  plots.energy = new Plot('plot-energy', 'time', 's', 'observed energy', 'J');
  view.onHello.push(resetHistory);
  view.onFrame.push(recordFrame);
  view.onDraw.push(drawPlots);
});
