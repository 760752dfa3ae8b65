// nanoteleop browser view (docs/live.md "Browser view"): connects to the server's WebSocket, keeps the newest frame
// and draws it once per animation frame (requestAnimationFrame), counting the frames drawn per second.
'use strict';

const view = {
  hello: null,      // the server's "hello" message
  frame: null,      // the newest "frame" message
  framesDrawn: 0,   // animation frames drawn since the last rate update
  drawRate: 0,      // frames/s drawn, shown in the header
  messages: 0,      // frame messages received
  socket: null,
  onHello: [],      // callbacks(hello) of the scene, the plots, the scrub bar
  onFrame: [],      // callbacks(frame) on every received frame
  onDraw: [],       // callbacks(frame) once per animation frame
  onRate: [],       // callbacks(frames per second) once a second
  rateNote: '',     // shown after the frame rate (the scene's resolution when lowered)
};
window.nanoteleopView = view;  // the browser test reads the counters here

// SI value -> text with an SI prefix: 1.2e-9 N -> "1.200 nN".
function formatSi(value, unit, digits = 4) {
  if (value === null || value === undefined || !Number.isFinite(value)) return '–';
  const prefixes = [[1e-15, 'f'], [1e-12, 'p'], [1e-9, 'n'], [1e-6, 'µ'], [1e-3, 'm'], [1, ''], [1e3, 'k']];
  const magnitude = Math.abs(value);
  let [scale, prefix] = [1, ''];
  if (magnitude > 0) {
    for (const [s, p] of prefixes) if (magnitude >= s * 0.9995) [scale, prefix] = [s, p];
  }
  return (value / scale).toPrecision(digits) + ' ' + prefix + unit;
}

function setText(id, text, cls) {
  const element = document.getElementById(id);
  if (element.textContent !== text) element.textContent = text;
  if (cls !== undefined && element.className !== cls) element.className = cls;
}

function showNumbers(f) {
  setText('v-time', formatSi(f.time_s, 's'));
  setText('v-gap', formatSi(f.gap_m, 'm'));
  setText('v-tip', formatSi(f.tip_force_N[2], 'N'));
  setText('v-felt', formatSi(f.felt_force_N[2], 'N'));
  setText('v-deflection', formatSi(f.deflection_m, 'm'));
  setText('v-contact', f.contact, f.contact === 'free' ? '' : 'warn');
  setText('v-energy', formatSi(f.energy_observed_J[2], 'J'));
  setText('v-hand', f.hand_position_m.map((v) => formatSi(v, 'm', 3)).join(', '));
  setText('v-scales', 'α_f ' + f.force_scale.toPrecision(3) + ', α_p ' + f.position_scale.toPrecision(3));
  const safety = f.emergency_stop ? 'E-STOP' : f.dead_man_released ? 'dead-man released' :
      f.clutch_open ? 'clutch open' : 'engaged';
  setText('v-safety', safety, safety === 'engaged' ? 'good' : 'bad');
  setText('link', f.link_up ? 'link up' : 'LINK DOWN', f.link_up ? 'good' : 'bad');
  if (view.hello && view.hello.mode === 'live') {
    const l = f.loop;
    const late = l.overruns > 0 || l.deadline_misses > 0;
    setText('loop', 'loop ' + formatSi(l.period_s > 0 ? 1 / l.period_s : NaN, 'Hz', 3) + ', ' + l.overruns +
        ' overruns, ' + l.deadline_misses + ' misses', late ? 'warn' : 'good');
  }
}

function connect() {
  const token = new URLSearchParams(location.search).get('token');
  const url = (location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws' +
      (token ? '?token=' + encodeURIComponent(token) : '');
  const socket = new WebSocket(url);
  view.socket = socket;
  socket.onopen = () => setText('connection', 'connected', 'good');
  socket.onclose = () => {
    setText('connection', 'disconnected', 'bad');
    setTimeout(connect, 1000);
  };
  socket.onmessage = (event) => {
    const message = JSON.parse(event.data);
    if (message.type === 'hello') {
      view.hello = message;
      setText('title', message.scene.title);
      setText('mode', message.mode === 'live' ? 'live' : 'run ' + message.run.source);
      for (const callback of view.onHello) callback(message);
    } else if (message.type === 'frame') {
      view.frame = message;
      view.messages += 1;
      for (const callback of view.onFrame) callback(message);
    }
  };
}

// Scrub mode (a finished run): the slider seeks, the button plays and pauses this page's cursor on the server.
function setUpScrub(hello) {
  const bar = document.getElementById('scrub');
  bar.hidden = hello.mode !== 'scrub';
  if (hello.mode !== 'scrub') return;
  const slider = document.getElementById('slider');
  slider.max = String(hello.run.frames - 1);
  slider.oninput = () => view.send({type: 'seek', index: Number(slider.value)});
  document.getElementById('play').onclick = () => {
    view.send({type: view.frame && view.frame.playing ? 'pause' : 'play'});
  };
}
view.onHello.push(setUpScrub);
view.onDraw.push((f) => {
  if (!view.hello || view.hello.mode !== 'scrub') return;
  const slider = document.getElementById('slider');
  if (document.activeElement !== slider || f.playing) slider.value = String(f.index);
  setText('play', f.playing ? 'pause' : 'play');
  setText('scrub-time', formatSi(f.time_s, 's') + ' of ' + formatSi(view.hello.run.end_time_s, 's') +
      ' (frame ' + (f.index + 1) + ' of ' + view.hello.run.frames + ')');
});

// Sends a message to the server when connected (the scrub bar, the browser device).
view.send = (message) => {
  if (view.socket && view.socket.readyState === WebSocket.OPEN) view.socket.send(JSON.stringify(message));
};

let rateStart = performance.now();
function draw(now) {
  view.framesDrawn += 1;
  if (now - rateStart >= 1000) {
    view.drawRate = view.framesDrawn * 1000 / (now - rateStart);
    view.framesDrawn = 0;
    rateStart = now;
    for (const callback of view.onRate) callback(view.drawRate);
    setText('fps', view.drawRate.toFixed(0) + ' frames/s' + view.rateNote, view.drawRate >= 30 ? 'good' : 'warn');
  }
  if (view.frame) {
    const start = performance.now();
    showNumbers(view.frame);
    for (const callback of view.onDraw) callback(view.frame);
    view.drawTime_s = (performance.now() - start) / 1000;  // the last frame's drawing, for the test's report
  }
  requestAnimationFrame(draw);
}

window.addEventListener('load', () => {
  connect();
  requestAnimationFrame(draw);
});
