// The explorer's two charts, drawn from the module's reply: the frequency response of Eq. (13)
// with the operating point, and the lift curves against the flight speed and θa. Each draws
// into the canvas and legend of its `view`; nothing here computes a model number.
window.PiezowingCharts = (function () {
  'use strict';

  const {el} = window.PiezowingFormat;

  const COLORS = {stable: '#2f6db5', unstable: '#c0392b', operating: '#e08a00', integration: '#2e8b57',
    band: 'rgba(127, 127, 127, 0.13)'};

  // Ticks at 1, 2 or 5 times a power of ten, about `count` of them.
  function ticks(lo, hi, count) {
    const raw = (hi - lo) / count;
    const power = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map(f => f * power).find(s => s >= raw);
    const out = [];
    for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push(Number(t.toPrecision(12)));
    return out;
  }

  // A canvas sized to `width` × `height` CSS pixels at the screen's density, cleared, its
  // context in CSS pixels with the page's font.
  function sized(canvas, width, height, layout) {
    const ratio = window.devicePixelRatio || 1;
    canvas.width = Math.round(width * ratio);
    canvas.height = Math.round(height * ratio);
    canvas.style.width = `${width}px`;
    canvas.style.height = `${height}px`;
    const g = canvas.getContext('2d');
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, width, height);
    g.font = `12px ${layout.font}`;
    return g;
  }

  function drawChart(reply, layout, view) {
    const canvas = view.canvas;
    const width = layout.width;
    const height = Math.round(Math.min(380, Math.max(260, width * 0.5)));
    const g = sized(canvas, width, height, layout);
    const fg = layout.fg;
    const r = reply.response;
    view.legend.textContent = '';
    if ('error' in r) {
      g.fillStyle = fg;
      g.fillText(`No frequency response: ${r.error.message}`, 10, 24);
      canvas.dataset.drawn = '';
      return;
    }
    const resp = r.ok;
    const s = 'ok' in reply.structure ? reply.structure.ok : null;
    let top = 0;
    for (const list of resp.branches) for (const p of list) top = Math.max(top, p.amplitude_m);
    if (s) top = Math.max(top, s.tip_amplitude_m, s.integration ? s.integration.first_harmonic_m : 0);
    top = top > 0 ? top * 1.08 : 1e-3;
    const pad = {left: 58, right: 14, top: 14, bottom: 40};
    const X = f => pad.left + (f - resp.from_hz) / (resp.to_hz - resp.from_hz) * (width - pad.left - pad.right);
    const Y = a => height - pad.bottom - a / top * (height - pad.top - pad.bottom);
    // The range where the first-order expansion's detuning check passes.
    const [bandLo, bandHi] = resp.expansion_range_hz;
    const x0 = Math.max(X(bandLo), pad.left), x1 = Math.min(X(bandHi), width - pad.right);
    if (x1 > x0) { g.fillStyle = COLORS.band; g.fillRect(x0, pad.top, x1 - x0, height - pad.top - pad.bottom); }
    // Axes and ticks.
    g.strokeStyle = fg; g.fillStyle = fg; g.lineWidth = 1; g.setLineDash([]);
    g.strokeRect(pad.left, pad.top, width - pad.left - pad.right, height - pad.top - pad.bottom);
    g.textAlign = 'center'; g.textBaseline = 'top';
    for (const t of ticks(resp.from_hz, resp.to_hz, Math.max(4, Math.floor(width / 90)))) {
      g.beginPath(); g.moveTo(X(t), height - pad.bottom); g.lineTo(X(t), height - pad.bottom + 4); g.stroke();
      g.fillText(String(t), X(t), height - pad.bottom + 6);
    }
    g.fillText('drive frequency (Hz)', pad.left + (width - pad.left - pad.right) / 2, height - 16);
    g.textAlign = 'right'; g.textBaseline = 'middle';
    for (const t of ticks(0, top * 1e3, 5)) {
      g.beginPath(); g.moveTo(pad.left - 4, Y(t / 1e3)); g.lineTo(pad.left, Y(t / 1e3)); g.stroke();
      g.fillText(String(t), pad.left - 6, Y(t / 1e3));
    }
    g.save(); g.translate(14, pad.top + (height - pad.top - pad.bottom) / 2); g.rotate(-Math.PI / 2);
    g.textAlign = 'center'; g.fillText('tip amplitude (mm)', 0, 0); g.restore();
    // The curves: a point continues the line of the same curve at the previous frequency (or
    // the only solution there, where there is one on both sides); stable solid, unstable dashed.
    const lines = [];
    let open = new Map();
    resp.frequencies_hz.forEach((f, i) => {
      const next = new Map();
      const here = resp.branches[i];
      const before = i > 0 ? resp.branches[i - 1] : [];
      here.forEach((p, j) => {
        const pt = [X(f), Y(p.amplitude_m)];
        let k = before.findIndex(q => q.curve === p.curve);
        if (k < 0 && before.length === 1 && here.length === 1) k = 0;
        if (k < 0) {
          const line = {stable: p.stable, points: [pt]};
          lines.push(line);
          next.set(j, line);
          return;
        }
        const q = before[k];
        const stable = p.stable && q.stable;
        let line = open.get(k);
        if (!line || line.stable !== stable) {
          line = {stable, points: [[X(resp.frequencies_hz[i - 1]), Y(q.amplitude_m)]]};
          lines.push(line);
        }
        line.points.push(pt);
        next.set(j, line);
      });
      open = next;
    });
    for (const line of lines) {
      if (line.points.length < 2) continue;
      g.strokeStyle = line.stable ? COLORS.stable : COLORS.unstable;
      g.lineWidth = line.stable ? 2 : 1.5;
      g.setLineDash(line.stable ? [] : [6, 4]);
      g.beginPath();
      line.points.forEach(([x, y], i) => (i ? g.lineTo(x, y) : g.moveTo(x, y)));
      g.stroke();
    }
    // The drive, the operating point and the state reached from rest.
    g.setLineDash([2, 3]); g.strokeStyle = fg; g.lineWidth = 1;
    const xd = X(reply.model.drive_frequency_hz);
    g.beginPath(); g.moveTo(xd, pad.top); g.lineTo(xd, height - pad.bottom); g.stroke();
    g.setLineDash([]);
    if (s) {
      if (s.integration) {
        const xi = xd, yi = Y(s.integration.first_harmonic_m);
        g.strokeStyle = COLORS.integration; g.lineWidth = 2;
        g.beginPath(); g.moveTo(xi - 6, yi - 6); g.lineTo(xi + 6, yi + 6); g.moveTo(xi - 6, yi + 6); g.lineTo(xi + 6, yi - 6); g.stroke();
      }
      for (const a of s.other_stable_amplitudes_m) {
        g.strokeStyle = COLORS.operating; g.lineWidth = 2;
        g.beginPath(); g.arc(xd, Y(a), 5, 0, 2 * Math.PI); g.stroke();
      }
      g.fillStyle = COLORS.operating; g.strokeStyle = fg; g.lineWidth = 1;
      g.beginPath(); g.arc(xd, Y(s.tip_amplitude_m), 5.5, 0, 2 * Math.PI); g.fill(); g.stroke();
    }
    g.restore();
    canvas.dataset.drawn = String(view.redraw);
    const swatch = (style, text) => el('span', {class: 'pw-key'}, [el('span', {class: 'pw-swatch', style}), text]);
    view.legend.appendChild(swatch(`border-top: 2px solid ${COLORS.stable}`, 'stable branch'));
    view.legend.appendChild(swatch(`border-top: 2px dashed ${COLORS.unstable}`, 'unstable branch'));
    view.legend.appendChild(swatch(`background: ${COLORS.operating}; border-radius: 50%; height: 10px; width: 10px`, 'the reported state'));
    if (s && s.other_stable_amplitudes_m.length) {
      view.legend.appendChild(swatch(`border: 2px solid ${COLORS.operating}; border-radius: 50%; height: 7px; width: 7px`, 'another stable state'));
    }
    if (s && s.integration) view.legend.appendChild(swatch(`color: ${COLORS.integration}`, '\u00d7 time integration from rest'));
    view.legend.appendChild(swatch(`background: ${COLORS.band}; height: 10px`, `|\u03c3|/\u03c9 \u2264 ${resp.detuning_limit}, where the first-order expansion holds`));
    view.legend.appendChild(el('span', {class: 'pw-key'}, [`Eq. (13) at ${resp.voltage_v} V, ${resp.points} frequencies from ${resp.from_hz} to ${resp.to_hz} Hz; the dotted line is the drive.`]));
  }


  // Two panels side by side: the reported lift (g, as the aerodynamics panel reports it) against
  // the flight speed at the set θa, and against θa at the set speed, at the operating tip; a
  // point whose checks fail is ringed. The module's numbers are drawn as they are.
  function drawCurves(reply, c, layout, view) {
    const width = layout.width;
    const height = 240;
    const g = sized(view.canvas, width, height, layout);
    g.fillStyle = layout.fg;
    view.legend.textContent = '';
    if ('error' in c) {
      g.fillText(`No lift curves: ${c.error.message}`, 10, 24);
      return;
    }
    const panels = [[c.ok.speed, 'flight speed U (m/s)', reply.request.flight_speed_m_s],
      [c.ok.theta_a, 'flapping-axis pitch \u03b8a (deg)', reply.request.theta_a_deg]];
    const w = width / 2;
    panels.forEach(([curve, label, at], k) => {
      const pad = {left: 48 + k * w, right: 12, top: 12, bottom: 36};
      const lifts = curve.points.map(p => p.lift_g);
      let lo = Math.min(0, ...lifts), hi = Math.max(...lifts);
      if (!(hi > lo)) hi = lo + 1;
      const x0 = curve.values[0], x1 = curve.values[curve.values.length - 1];
      const X = x => pad.left + (x - x0) / (x1 - x0) * (w - 60);
      const Y = y => height - pad.bottom - (y - lo) / (hi - lo) * (height - pad.top - pad.bottom);
      g.strokeStyle = layout.fg; g.lineWidth = 1; g.setLineDash([]);
      g.strokeRect(pad.left, pad.top, w - 60, height - pad.top - pad.bottom);
      g.textAlign = 'center'; g.textBaseline = 'top';
      for (const t of ticks(x0, x1, 4)) g.fillText(String(t), X(t), height - pad.bottom + 4);
      g.fillText(label, pad.left + (w - 60) / 2, height - 16);
      g.textAlign = 'right'; g.textBaseline = 'middle';
      for (const t of ticks(lo, hi, 4)) g.fillText(String(t), pad.left - 4, Y(t));
      g.strokeStyle = COLORS.stable; g.lineWidth = 2;
      g.beginPath();
      curve.values.forEach((x, i) => (i ? g.lineTo(X(x), Y(lifts[i])) : g.moveTo(X(x), Y(lifts[i]))));
      g.stroke();
      curve.points.forEach((p, i) => {
        if (p.validity.ok) return;
        g.strokeStyle = COLORS.unstable; g.lineWidth = 1;
        g.beginPath(); g.arc(X(curve.values[i]), Y(lifts[i]), 2.5, 0, 2 * Math.PI); g.stroke();
      });
      if (at >= x0 && at <= x1 && 'ok' in reply.aero) {
        g.fillStyle = COLORS.operating;
        g.beginPath(); g.arc(X(at), Y(reply.aero.ok.lift_g), 5, 0, 2 * Math.PI); g.fill();
        g.fillStyle = layout.fg;
      }
    });
    view.legend.appendChild(el('span', {class: 'pw-key'}, [
      `The reported lift (g; ${reply.aero && 'ok' in reply.aero ? reply.aero.ok.span_integral : 'as the aerodynamics panel reports it'}) at the operating tip; ${c.ok.speed.points.length} points each; `
      + 'a red ring marks a point whose checks fail; the orange dot is the point above.']));
  }

  return {drawChart, drawCurves};
})();
