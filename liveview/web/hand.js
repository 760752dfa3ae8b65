// The `browser` device (liveview/browser_driver.h): in a live session that drives it, a drag on the scene moves
// the hand in x/y (the whole canvas spans the workspace), shift-drag or the wheel in z. The new hand position goes
// to the server at most once per animation frame; the primary button (the dead-man switch) is held while dragging.
'use strict';

const hand = {
  enabled: false, lower: null, upper: null,
  dragging: false, start: null, startX: 0, startY: 0, shiftZ: false,
  position: null,   // the hand the page commands, m (M)
  pending: false,   // a position not yet sent
  sent: 0,          // hand messages sent (the browser test reads it)
};

function clampHand(p) {
  return p.map((v, i) => Math.min(hand.upper[i], Math.max(hand.lower[i], v)));
}

function setUpHand(hello) {
  hand.enabled = hello.mode === 'live' && !!hello.hand;
  document.getElementById('hand-hint').hidden = !hand.enabled;
  if (!hand.enabled) return;
  hand.lower = hello.hand.workspace_lower_m;
  hand.upper = hello.hand.workspace_upper_m;
  hand.position = null;
}

function currentHand() {
  if (hand.position) return hand.position;
  return view.frame ? view.frame.hand_position_m.slice() : hand.lower.map((v, i) => (v + hand.upper[i]) / 2);
}

window.addEventListener('load', () => {
  const area = document.getElementById('scene');
  area.addEventListener('pointerdown', (event) => {
    if (!hand.enabled) return;
    Object.assign(hand, {dragging: true, start: currentHand(), startX: event.clientX, startY: event.clientY});
    area.setPointerCapture(event.pointerId);
    hand.position = hand.start.slice();
    hand.pending = true;
  });
  area.addEventListener('pointermove', (event) => {
    if (!hand.enabled || !hand.dragging) return;
    const width = area.clientWidth, height = area.clientHeight;
    const dx = event.clientX - hand.startX, dy = hand.startY - event.clientY;  // screen up = +y (or +z)
    const extent = hand.upper.map((u, i) => u - hand.lower[i]);
    const p = hand.start.slice();
    p[0] += dx / width * extent[0];
    if (event.shiftKey) p[2] += dy / height * extent[2]; else p[1] += dy / height * extent[1];
    hand.position = clampHand(p);
    hand.pending = true;
  });
  const release = () => {
    if (!hand.dragging) return;
    hand.dragging = false;
    hand.pending = true;
  };
  area.addEventListener('pointerup', release);
  area.addEventListener('pointercancel', release);
  area.addEventListener('wheel', (event) => {
    if (!hand.enabled) return;
    event.preventDefault();
    const p = currentHand().slice();
    p[2] -= event.deltaY / 2000 * (hand.upper[2] - hand.lower[2]);
    hand.position = clampHand(p);
    hand.pending = true;
  }, {passive: false});

  view.onHello.push(setUpHand);
  view.onDraw.push(() => {
    if (!hand.enabled || !hand.pending) return;
    view.send({type: 'hand', p_m: hand.position, buttons: hand.dragging ? 1 : 0});
    hand.pending = false;
    hand.sent += 1;
  });
});
window.nanoteleopHand = hand;
