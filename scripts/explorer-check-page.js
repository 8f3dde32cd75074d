// The page side of scripts/explorer-check.py: evaluated in the explorer's page, it applies an
// operating point as a reader does, awaits and times the redraw and the lift curves after it,
// and collects every number shown.
window.__pwCheck = {
  root: () => document.getElementById('piezowing-explorer'),
  ready() {
    return new Promise((resolve, reject) => {
      const t0 = performance.now();
      const poll = () => {
        const r = this.root();
        if (r && Number(r.dataset.redraws || 0) > 0) resolve(true);
        else if (r && r.dataset.state === 'error') reject(new Error('explorer error: ' + r.textContent.slice(0, 300)));
        else if (performance.now() - t0 > 30000) reject(new Error('the explorer did not draw in 30 s'));
        else setTimeout(poll, 20);
      };
      poll();
    });
  },
  collect() {
    const root = this.root();
    const values = {};
    for (const e of root.querySelectorAll('[data-key]')) {
      values[e.dataset.key] = {value: e.dataset.value, text: e.textContent, scale: e.dataset.scale || null};
    }
    const reply = window.piezowingExplorer.reply;
    const ok = reply && reply.ok;
    const response = ok && ok.response.ok ? ok.response.ok : null;
    return {
      values, state: root.dataset.state, inputs: JSON.parse(root.dataset.inputs || 'null'),
      error: reply && reply.error ? reply.error.message : null,
      errorKind: reply && reply.error ? reply.error.kind : null,
      href: location.href,
      messages: Array.from(root.querySelectorAll('.pw-messages p')).map(p => p.textContent),
      response: response ? {frequencies_hz: response.frequencies_hz, branches: response.branches} : null,
      drawn: root.querySelector('canvas').dataset.drawn, redraws: root.dataset.redraws,
      computeMs: Number(root.dataset.computeMs), redrawMs: Number(root.dataset.redrawMs),
    };
  },
  async apply(point) {
    const root = this.root();
    const before = Number(root.dataset.redraws);
    const done = new Promise(resolve => {
      const observer = new MutationObserver(() => {
        // Reading offsetHeight lays the page out: the time includes the layout of the new numbers.
        if (Number(root.dataset.redraws) > before) { observer.disconnect(); void root.offsetHeight; resolve(performance.now()); }
      });
      observer.observe(root, {attributes: true, attributeFilter: ['data-redraws']});
    });
    const started = performance.now();
    const radio = root.querySelector(`input[name="pw-configuration"][value="${point.configuration}"]`);
    if (!radio.checked) { radio.checked = true; radio.dispatchEvent(new Event('change', {bubbles: true})); }
    root.querySelector('.pw-reset').click();
    for (const [key, text] of Object.entries(point.set)) {
      const box = root.querySelector(`input.pw-number[data-control="${key}"]`);
      box.value = text;
      box.dispatchEvent(new Event('input', {bubbles: true}));
    }
    const finished = await done;
    // The next animation frame after the redraw: the frame that puts it on the screen.
    const frame = await new Promise(resolve => requestAnimationFrame(() => resolve(performance.now())));
    // Then the lift curves, which the page draws after the point (none after a refused input).
    const curves = await new Promise((resolve, reject) => {
      const poll = () => {
        if (root.dataset.state !== 'ok') resolve(null);
        else if (root.dataset.curvesDrawn === root.dataset.redraws) resolve(performance.now());
        else if (performance.now() - started > 30000) reject(new Error('the lift curves were not drawn in 30 s'));
        else setTimeout(poll, 1);
      };
      poll();
    });
    return Object.assign(this.collect(), {inputToRedrawMs: finished - started, inputToFrameMs: frame - started,
      inputToCurvesMs: curves === null ? null : curves - started, curvesMs: Number(root.dataset.curvesMs)});
  },
  box() {
    const r = this.root().getBoundingClientRect();
    return {x: r.left + window.scrollX, y: r.top + window.scrollY, width: r.width, height: r.height};
  },
  overflow() {
    // Elements of the explorer wider than the explorer (cut off or pushing the page sideways).
    const root = this.root();
    const right = root.getBoundingClientRect().right + 1;
    return Array.from(root.querySelectorAll('*')).filter(e => e.getBoundingClientRect().right > right)
      .map(e => e.tagName.toLowerCase() + (e.className ? '.' + String(e.className).split(' ')[0] : '')).slice(0, 10);
  },
};
true
