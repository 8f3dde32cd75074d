// The explorer's formatting helpers (used by explorer.js and charts.js): DOM elements, the
// exact decimal shift between a shown unit and SI, and the shown numbers and words, each with
// its key and full value for scripts/explorer-check.py.
window.PiezowingFormat = (function () {
  'use strict';

  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === null || v === undefined || v === false) continue;
      if (k === 'text') e.textContent = v;
      else if (k === 'class') e.className = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v === true ? '' : String(v));
    }
    for (const c of [].concat(children || [])) {
      if (c === null || c === undefined) continue;
      e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
    }
    return e;
  }

  // The decimal text `text` times 10^k, as decimal text: exact, no binary arithmetic, so
  // "12.3" mm becomes "12.3e-3" m, which reads as the double nearest to 0.0123.
  function shiftDecimal(text, k) {
    const m = /^\s*([+-]?(?:\d+\.?\d*|\.\d+))(?:[eE]([+-]?\d+))?\s*$/.exec(text);
    if (!m) return null;
    const exponent = (m[2] ? parseInt(m[2], 10) : 0) + k;
    return exponent === 0 ? m[1] : m[1] + 'e' + exponent;
  }

  // A typed value in the shown unit as SI (10^-shift of it), or null if it is no number.
  function parseShown(text, shift) {
    const t = shiftDecimal(text, -shift);
    if (t === null) return null;
    const x = Number(t);
    return Number.isFinite(x) ? x : null;
  }

  // A number with `digits` significant digits, without trailing zeros.
  function trimmed(x, digits) {
    if (!Number.isFinite(x)) return String(x);
    if (x === 0) return '0';
    let s = x.toPrecision(digits);
    if (s.includes('e')) {
      const [m, e] = s.split('e');
      return (m.includes('.') ? m.replace(/0+$/, '').replace(/\.$/, '') : m) + 'e' + e;
    }
    return s.includes('.') ? s.replace(/0+$/, '').replace(/\.$/, '') : s;
  }

  // A shown number: formatted text, with the full value and where it comes from.
  function num(key, value, scale, digits, unit) {
    const text = value === null || value === undefined ? 'n/a'
      : trimmedFixed(value * scale, digits) + (unit ? '\u2009' + unit : '');
    return el('span', {
      class: 'pw-num', 'data-key': key, 'data-value': String(value),
      'data-scale': String(scale), title: value === null ? null : `${value} (SI)`, text,
    });
  }

  // `digits` significant digits, keeping the zeros (so a column of numbers lines up).
  function trimmedFixed(x, digits) {
    if (!Number.isFinite(x)) return String(x);
    if (x === 0) return '0';
    const magnitude = Math.floor(Math.log10(Math.abs(x)));
    if (magnitude >= 6 || magnitude <= -4) return x.toExponential(digits - 1);
    return x.toFixed(Math.max(0, digits - 1 - magnitude));
  }

  // A shown word (a method, a verdict) with its key.
  function word(key, value, text) {
    return el('span', {'data-key': key, 'data-value': String(value), text: text});
  }

  return {el, shiftDecimal, parseShown, trimmed, num, trimmedFixed, word};
})();
