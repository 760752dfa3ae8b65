#!/usr/bin/env node
// The browser view in Debian's headless Chromium, driven over the DevTools protocol by puppeteer-core (installed
// into tests/liveview/node_modules by scripts/install-deps.sh). Against browser_fixture (a live view whose frames
// follow known formulas, with the `browser` device): the page loads without console errors, the values shown follow
// the frames, the page draws at >= 30 frames/s, a mouse drag on the scene moves the hand that the BrowserDriver
// reads (and the tip with it), and a screenshot is kept as an artefact.
// Usage: browser_view_test.js FIXTURE ARTEFACT_DIR. Exit 0 passed, 1 failed, 77 skipped (says why).
'use strict';
const {spawn} = require('child_process');
const fs = require('fs');
const path = require('path');
const readline = require('readline');

const [fixturePath, artefactDir] = process.argv.slice(2);
const chromium = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => fs.existsSync(p));
if (!chromium) {
  console.log('skipped: Debian\'s chromium is not installed (bash scripts/install-deps.sh installs it)');
  process.exit(77);
}
let puppeteer;
try {
  puppeteer = require(path.join(__dirname, 'node_modules', 'puppeteer-core'));
} catch (error) {
  console.log('skipped: puppeteer-core is not in tests/liveview/node_modules (bash scripts/install-deps.sh installs it)');
  process.exit(77);
}

const failures = [];
function check(ok, what) {
  console.log((ok ? 'ok   ' : 'FAIL ') + what);
  if (!ok) failures.push(what);
}
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

// "23.45 nm" -> 2.345e-8.
function parseSi(text) {
  const match = /^(-?[0-9.e+-]+) ([fpnµmk]?)(\S+)$/.exec(text.trim());
  if (!match) return NaN;
  const factor = {f: 1e-15, p: 1e-12, n: 1e-9, 'µ': 1e-6, m: 1e-3, '': 1, k: 1e3}[match[2]];
  return Number(match[1]) * factor;
}

async function main() {
  const fixture = spawn(fixturePath, [], {stdio: ['pipe', 'pipe', 'inherit']});
  const lines = readline.createInterface({input: fixture.stdout});
  const hands = [];
  const url = await new Promise((resolve, reject) => {
    lines.once('line', resolve);
    fixture.once('exit', (code) => reject(new Error('the fixture exited with ' + code)));
  });
  lines.on('line', (line) => {
    const fields = line.split(' ');
    if (fields[0] === 'hand') hands.push(fields.slice(1).map(Number));
  });
  check(/^http:\/\/127\.0\.0\.1:\d+\/$/.test(url), 'the fixture prints the URL first: ' + url);

  const browser = await puppeteer.launch({
    executablePath: chromium, headless: true,
    args: ['--no-sandbox', '--window-size=1280,800'],
  });
  try {
    const page = await browser.newPage();
    await page.setViewport({width: 1280, height: 800});
    const errors = [];
    page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
    page.on('pageerror', (error) => errors.push(error.message));
    await page.goto(url, {waitUntil: 'load'});
    await page.waitForFunction(() => window.nanoteleopView && nanoteleopView.messages > 10, {timeout: 20000});
    check(await page.evaluate(() => typeof THREE === 'object' && THREE.REVISION === '111'),
        'three.js r111 comes from the server (Debian libjs-three)');

    // The values shown follow the frames: the gap shown at the time shown is the fixture's formula, within what
    // the 4 digits shown of each allow: half a unit of the gap's last digit, plus the gap's largest rate
    // (5 nm · π/s) times half a unit of the time's last digit.
    const halfUnit = (text) => {
      const digits = text.split(' ')[0].split('.')[1] || '';
      return 0.5 * Math.pow(10, -digits.length) * parseSi('1 ' + text.split(' ')[1]);
    };
    let worst = 0;
    for (let i = 0; i < 5; ++i) {
      await sleep(300);
      const shown = await page.evaluate(() => ({
        time: document.getElementById('v-time').textContent, gap: document.getElementById('v-gap').textContent,
        tip: document.getElementById('v-tip').textContent}));
      const t = parseSi(shown.time), gap = parseSi(shown.gap);
      const expected = 20e-9 + 5e-9 * Math.sin(Math.PI * t);
      const allowed = halfUnit(shown.gap) + 5e-9 * Math.PI * halfUnit(shown.time);
      worst = Math.max(worst, Math.abs(gap - expected) / allowed);
      if (i === 0) console.log('     shown: time ' + shown.time + ', gap ' + shown.gap + ', tip force ' + shown.tip);
    }
    check(worst <= 1.0001, 'the gap shown follows the frames (worst deviation ' + worst.toFixed(2) +
        ' of what the digits shown allow)');

    // The frame rate, counted by the page each second: the median of three seconds once the scene's dynamic
    // resolution has settled (scene.js lowers it for a software renderer).
    await sleep(2000);
    const rates = [];
    for (let i = 0; i < 3; ++i) {
      await sleep(1000);
      rates.push(await page.evaluate(() => nanoteleopView.drawRate));
    }
    const rate = rates.sort((a, b) => a - b)[1];
    const note = await page.evaluate(() => nanoteleopView.rateNote);
    // >= 30 frames/s while the machine has a core to spare for the browser; on a machine loaded beyond its cores
    // by other work (a shared CI host) only that the page keeps drawing, with the load said.
    const load = require('os').loadavg()[0], cores = require('os').cpus().length;
    const floor = load < cores ? 30 : 10;
    check(rate >= floor, 'the page draws at >= ' + floor + ' frames/s (median ' + rate.toFixed(1) + ' frames/s' + note +
        ', load ' + load.toFixed(1) + ' on ' + cores + ' cores)');

    // A drag of 200 px to the right on the scene moves the hand by 200/width of the workspace's x extent.
    const box = await (await page.$('#scene')).boundingBox();
    const hello = await page.evaluate(() => nanoteleopView.hello.hand);
    const before = await page.evaluate(() => nanoteleopView.frame.hand_position_m);
    const x0 = box.x + box.width / 2, y0 = box.y + box.height / 2;
    await page.mouse.move(x0, y0);
    await page.mouse.down();
    for (let step = 1; step <= 10; ++step) {
      await page.mouse.move(x0 + 20 * step, y0);
      await sleep(30);
    }
    await sleep(300);
    const heldButtons = hands.length ? hands[hands.length - 1][3] : -1;
    await page.mouse.up();
    await sleep(500);
    const expectedX = before[0] + 200 / box.width * (hello.workspace_upper_m[0] - hello.workspace_lower_m[0]);
    const last = hands[hands.length - 1];
    check(last !== undefined && Math.abs(last[0] - expectedX) < 0.05 * Math.abs(expectedX - before[0]),
        'the BrowserDriver reads the dragged hand: x ' + (last ? last[0].toFixed(5) : 'none') + ' m, expected ' +
        expectedX.toFixed(5) + ' m (' + hands.length + ' new readings)');
    check(heldButtons === 1 && last[3] === 0, 'the primary button is held while dragging and released after');
    const after = await page.evaluate(() => ({hand: nanoteleopView.frame.hand_position_m,
      tip: nanoteleopView.frame.stage_position_m}));
    check(Math.abs(after.tip[0] - 1e-6 * last[0]) < 1e-12, 'the tip follows the hand in the frames the page shows (' +
        (after.tip[0] * 1e9).toFixed(2) + ' nm)');

    fs.mkdirSync(artefactDir, {recursive: true});
    const shot = path.join(artefactDir, 'browser_view.png');
    await page.screenshot({path: shot});
    check(fs.statSync(shot).size > 10000, 'screenshot kept: ' + shot);
    check(errors.length === 0, 'no console errors' + (errors.length ? ': ' + errors.join(' | ') : ''));
  } finally {
    await browser.close();
    fixture.stdin.end();
    await new Promise((resolve) => fixture.once('exit', resolve));
  }
  console.log(failures.length === 0 ? 'browser view: all checks passed' : failures.length + ' checks failed');
  process.exit(failures.length === 0 ? 0 : 1);
}

main().catch((error) => {
  console.log('FAIL ' + error.stack);
  process.exit(1);
});
