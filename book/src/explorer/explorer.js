// The book's explorer (chapter "Explore the wing"): the controls, one call into the
// WebAssembly module of the model (crate src/explorer) per change, and the drawing.
//
// Every number shown comes from the module; this file only formats and draws. Each shown
// number carries its full value in `data-value` (the shortest decimal that reads back as the
// same double) under a `data-key` naming where it sits in the module's reply, so
// scripts/explorer-check.py can compare it with `piezowing --json` at the same inputs.
//
// It needs configurations.js (the configurations, written by `piezowing figures`) and
// module.js (the module as base64, written by `make figures`) to be loaded first. No
// framework, no network: it works from file:// as well as under `mdbook serve`.
(function () {
  'use strict';

  const root = document.getElementById('piezowing-explorer');
  if (!root) return;
  const DATA = window.PIEZOWING_EXPLORER_DATA;
  const WASM_BASE64 = window.PIEZOWING_EXPLORER_WASM;

  // The page's formatting helpers (format.js) and its two charts (charts.js).
  const {el, parseShown, trimmed, num, trimmedFixed, word} = window.PiezowingFormat;
  const charts = window.PiezowingCharts;

  // ------------------------------------------------------------------ the module

  let wasm = null;
  const encoder = new TextEncoder();
  const decoder = new TextDecoder();

  async function instantiate() {
    const binary = atob(WASM_BASE64);
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
    const {instance} = await WebAssembly.instantiate(bytes, {});
    wasm = instance.exports;
    const reply = call('piezowing_load', JSON.stringify(DATA));
    if ('error' in reply) throw new Error(reply.error.message);
  }

  // Write `text` into the module's memory, call `name` on it, read the JSON reply.
  function call(name, text) {
    const bytes = encoder.encode(text);
    const ptr = wasm.piezowing_alloc(bytes.length);
    new Uint8Array(wasm.memory.buffer, ptr, bytes.length).set(bytes);
    try {
      wasm[name](ptr, bytes.length);
    } finally {
      wasm.piezowing_free(ptr, bytes.length);
    }
    return lastModuleReply();
  }

  // The module's last reply, as JSON.
  function lastModuleReply() {
    const out = new Uint8Array(wasm.memory.buffer, wasm.piezowing_reply_ptr(), wasm.piezowing_reply_len());
    return JSON.parse(decoder.decode(out));
  }

  // ------------------------------------------------------------------ controls

  const sliders = DATA.presentation.sliders;
  const CONTROLS = [
    {key: 'voltage_v', label: 'Voltage amplitude V', unit: 'V', shift: 0, slider: sliders.voltage_v,
     start: c => DATA.presentation.start_voltage_v},
    {key: 'drive_hz', label: 'Drive frequency f', unit: 'Hz', shift: 0, slider: sliders.drive_frequency_hz,
     start: c => c.drive_hz},
    {key: 'piezo_length_m', label: 'Piezo length', unit: 'mm', shift: 3, slider: sliders.piezo_length_mm,
     start: c => c.beam.piezo.layer.length_m},
    {key: 'piezo_thickness_m', label: 'Piezo thickness', unit: '\u00b5m', shift: 6,
     slider: sliders.piezo_thickness_um, start: c => c.beam.piezo.layer.thickness_m},
    {key: 'd31_m_v', label: 'Piezo d31', unit: 'pm/V', shift: 12, slider: sliders.d31_pm_v,
     start: c => c.beam.piezo.actuation.d31_m_v},
    {key: 'substrate_thickness_m', label: 'Substrate thickness', unit: '\u00b5m', shift: 6,
     slider: sliders.substrate_thickness_um, start: c => c.beam.substrate.thickness_m},
    {key: 'wing_length_m', label: 'Wing length l', unit: 'mm', shift: 3, slider: sliders.wing_length_mm,
     start: c => c.beam.substrate.length_m},
    {key: 'chord_m', label: 'Chord c', unit: 'mm', shift: 3, slider: sliders.chord_mm,
     start: c => c.beam.substrate.width_m},
    {key: 'damping_ratio', label: 'Damping ratio \u03b6', unit: '', shift: 0, slider: sliders.damping_ratio,
     start: c => c.damping.ratio},
    {key: 'theta_a_deg', label: 'Flapping-axis pitch \u03b8a', unit: 'deg', shift: 0, slider: sliders.theta_a_deg,
     start: c => c.aero.theta_a_deg},
    {key: 'flight_speed_m_s', label: 'Flight speed U', unit: 'm/s', shift: 0, slider: sliders.flight_speed_m_s,
     start: c => c.aero.flight_speed_m_s},
  ];

  const configurationOf = name => DATA.configurations.find(c => c.name === name);
  const state = {configuration: DATA.configurations[0].name, values: {}, form: 'single', aero: {}};
  // The model forms a reader may add beside the single mode (the command line's --model).
  const FORMS = [['single', 'single mode only'], ['modes:3', 'N modes (3)'], ['modes:5', 'N modes (5)'],
    ['exact', 'the geometrically exact wing']];
  const boxes = {};

  // The value shown for SI value `x` (shown unit, 6 significant digits).
  const shown = (control, x) => trimmed(x * Math.pow(10, control.shift), 6);

  function setControl(control, value) {
    state.values[control.key] = value;
    const b = boxes[control.key];
    b.number.value = shown(control, value);
    b.range.value = String(value * Math.pow(10, control.shift));
  }

  // An aerodynamic option's value in the configuration, as its spelling.
  const ownOption = (c, key) => String(c.aero.options[key]);

  function setOption(key, value) {
    state.aero[key] = value;
    if (boxes[`aero.${key}`]) boxes[`aero.${key}`].value = value;
  }

  function startValues(name) {
    const c = configurationOf(name);
    for (const control of CONTROLS) setControl(control, control.start(c));
    for (const o of DATA.aero_options) setOption(o.key, ownOption(c, o.key));
  }

  function inputs() {
    return Object.assign({configuration: state.configuration}, state.values,
      {aero_variant: null, form: state.form === 'single' ? null : state.form,
       aero_options: Object.assign({}, state.aero)});
  }

  // The permalink: the inputs in the address's fragment, so a copied address opens the same
  // point (each value the shortest decimal of its double, so it reads back exactly).
  function writeLink() {
    const q = new URLSearchParams({configuration: state.configuration, form: state.form});
    for (const control of CONTROLS) {
      const x = state.values[control.key];
      if (x !== null && x !== undefined) q.set(control.key, String(x));
    }
    for (const [k, v] of Object.entries(state.aero)) q.set(`aero.${k}`, v);
    history.replaceState(null, '', '#explore?' + q.toString());
  }

  function readLink() {
    const m = /^#explore\?(.*)$/.exec(location.hash);
    if (!m) return;
    const q = new URLSearchParams(m[1]);
    if (q.has('configuration') && configurationOf(q.get('configuration'))) state.configuration = q.get('configuration');
    startValues(state.configuration);
    if (q.has('form') && FORMS.some(([f]) => f === q.get('form'))) state.form = q.get('form');
    for (const control of CONTROLS) {
      if (!q.has(control.key)) continue;
      const x = Number(q.get(control.key));
      if (Number.isFinite(x)) setControl(control, x);
    }
    for (const o of DATA.aero_options) {
      const v = q.get(`aero.${o.key}`);
      if (v !== null && o.values.some(c => c.spelling === v)) setOption(o.key, v);
    }
  }

  let scheduled = false;
  let redraws = 0;
  let lastReply = null;
  // The lift curves drawn last, the redraw they belong to, and the pending request's number.
  let lastCurves = null;
  let curvesOf = 0;
  let curvesToken = 0;

  // Recompute as soon as the event that changed an input is handled: changes made together
  // (a reset, a switch of configuration) are one computation. A slider sends at most one input
  // event per frame, so a drag never queues computations behind each other.
  function changed() {
    if (scheduled) return;
    scheduled = true;
    queueMicrotask(() => {
      scheduled = false;
      redraw();
    });
  }

  function buildControls() {
    const configurationBox = el('fieldset', {class: 'pw-configuration'}, [
      el('legend', {text: 'Configuration'}),
    ]);
    const description = el('p', {class: 'pw-description'});
    for (const c of DATA.configurations) {
      const id = `pw-configuration-${c.name}`;
      const radio = el('input', {type: 'radio', name: 'pw-configuration', id, value: c.name,
        checked: c.name === state.configuration});
      radio.addEventListener('change', () => {
        if (!radio.checked) return;
        const before = configurationOf(state.configuration);
        const after = configurationOf(c.name);
        // A value left at the old configuration's own moves to the new one's.
        for (const control of CONTROLS) {
          if (state.values[control.key] === control.start(before)) setControl(control, control.start(after));
        }
        for (const o of DATA.aero_options) {
          if (state.aero[o.key] === ownOption(before, o.key)) setOption(o.key, ownOption(after, o.key));
        }
        state.configuration = c.name;
        description.textContent = after.description;
        changed();
      });
      configurationBox.appendChild(el('label', {for: id, class: 'pw-radio'}, [radio, ` ${c.name}`]));
    }
    description.textContent = configurationOf(state.configuration).description;
    configurationBox.appendChild(description);

    const grid = el('div', {class: 'pw-grid'});
    for (const control of CONTROLS) {
      const id = `pw-${control.key}`;
      const s = control.slider;
      const range = el('input', {type: 'range', min: s.from, max: s.to, step: s.step,
        'aria-label': `${control.label} slider`, 'data-control': control.key});
      const number = el('input', {type: 'number', step: 'any', id, 'data-control': control.key,
        class: 'pw-number'});
      range.addEventListener('input', () => {
        number.value = range.value;
        number.classList.remove('pw-invalid');
        state.values[control.key] = parseShown(range.value, control.shift);
        changed();
      });
      number.addEventListener('input', () => {
        const x = parseShown(number.value, control.shift);
        number.classList.toggle('pw-invalid', x === null);
        state.values[control.key] = x;
        if (x !== null) range.value = String(x * Math.pow(10, control.shift));
        changed();
      });
      const fileValue = el('span', {class: 'pw-file-value'});
      boxes[control.key] = {range, number, fileValue};
      grid.appendChild(el('label', {for: id}, [control.label, fileValue]));
      grid.appendChild(range);
      grid.appendChild(number);
      grid.appendChild(el('span', {class: 'pw-unit', text: control.unit}));
    }
    const reset = el('button', {type: 'button', class: 'pw-reset', text: 'Back to the configuration\u2019s values',
      onclick: () => { startValues(state.configuration); changed(); }});
    // A better model form takes longer than a redraw: it is computed on the button only.
    const form = el('select', {class: 'pw-form', 'aria-label': 'Model form'},
      FORMS.map(([f, text]) => el('option', {value: f, text, selected: f === state.form})));
    boxes.form = form;
    const compute = el('button', {type: 'button', class: 'pw-compute', text: 'Compute',
      onclick: () => { state.form = form.value; changed(); }});
    const formBox = el('div', {class: 'pw-form-box'}, [el('label', {text: 'Model form beside the single mode: '}), form, compute]);
    // DeLaurier's options of the configuration flown, each a select of the model's own values.
    const aeroBox = el('fieldset', {class: 'pw-aero-options'}, [el('legend', {text: 'Aerodynamic options'})]);
    for (const o of DATA.aero_options) {
      const select = el('select', {class: 'pw-form', 'aria-label': o.key, 'data-option': o.key},
        o.values.map(v => el('option', {value: v.spelling, text: v.spelling, title: v.meaning})));
      select.addEventListener('change', () => { state.aero[o.key] = select.value; changed(); });
      boxes[`aero.${o.key}`] = select;
      aeroBox.appendChild(el('label', {class: 'pw-option'}, [el('code', {text: o.key}), ' ', select]));
    }
    const exportButton = el('button', {type: 'button', class: 'pw-export', text: 'Export this point (JSON)',
      onclick: () => exportPoint()});
    const link = el('button', {type: 'button', class: 'pw-link', text: 'Copy the permalink',
      onclick: () => copyText(location.href, link)});
    return el('div', {class: 'pw-controls'}, [configurationBox, grid, aeroBox, formBox,
      el('div', {class: 'pw-actions'}, [reset, exportButton, link])]);
  }

  function showFileValues() {
    const c = configurationOf(state.configuration);
    for (const control of CONTROLS) {
      const start = control.start(c);
      const isStart = state.values[control.key] === start;
      const b = boxes[control.key];
      b.fileValue.textContent = isStart ? '' : `was ${shown(control, start)}${control.unit ? '\u2009' + control.unit : ''}`;
      b.fileValue.title = isStart ? '' : 'the value this configuration starts from';
    }
  }

  // ------------------------------------------------------------------ layout

  const parts = {};

  function buildLayout() {
    parts.messages = el('div', {class: 'pw-messages', role: 'status'});
    parts.canvas = el('canvas', {class: 'pw-canvas', role: 'img',
      'aria-label': 'Multiple-scales frequency response: tip amplitude against drive frequency'});
    parts.legend = el('figcaption', {class: 'pw-legend'});
    parts.structure = el('div', {class: 'pw-panel'});
    parts.aero = el('div', {class: 'pw-panel'});
    parts.checks = el('div', {class: 'pw-checks'});
    parts.commands = el('div', {class: 'pw-commands'});
    parts.status = el('p', {class: 'pw-status'});
    root.textContent = '';
    root.appendChild(buildControls());
    root.appendChild(parts.messages);
    root.appendChild(el('figure', {class: 'pw-chart'}, [parts.canvas, parts.legend]));
    root.appendChild(el('div', {class: 'pw-panels'}, [parts.structure, parts.aero]));
    parts.curves = el('canvas', {class: 'pw-canvas', role: 'img',
      'aria-label': 'Lift of the pair against the flight speed and against the flapping-axis pitch'});
    parts.curvesLegend = el('figcaption', {class: 'pw-legend'});
    root.appendChild(el('figure', {class: 'pw-chart'}, [parts.curves, parts.curvesLegend]));
    root.appendChild(parts.checks);
    root.appendChild(parts.commands);
    root.appendChild(parts.status);
  }

  function message(kind, text) {
    parts.messages.appendChild(el('p', {class: `pw-${kind}`, text}));
  }

  // ------------------------------------------------------------------ panels

  const METHOD = {
    multiple_scales: 'multiple scales, Eq. (13)',
    time_integration: 'time integration of Eq. (11) from rest',
  };
  const DAMPING = {
    calibrated: c => `calibrated: the paper's ${trimmed(c.damping.calibration.target_m * 1e3, 4)} mm at ${c.damping.calibration.voltage_v} V`,
    kept_from_calibration: c => `kept from the calibration of the unchanged wing (${trimmed(c.damping.calibration.target_m * 1e3, 4)} mm at ${c.damping.calibration.voltage_v} V)`,
    assumed: () => 'assumed in the parameter file',
    given: () => 'given here',
  };

  function row(label, value, note) {
    return el('tr', {}, [el('th', {scope: 'row', text: label}), el('td', {}, [value]),
      el('td', {class: 'pw-note'}, [].concat(note || []))]);
  }

  function verdict(key, ok) {
    return el('span', {class: ok ? 'pw-ok' : 'pw-fail', 'data-key': key, 'data-value': String(ok),
      text: ok ? '\u2713 checks pass' : '\u2717 checks fail'});
  }

  function drawStructure(reply) {
    const c = configurationOf(reply.configuration);
    const m = reply.model;
    const body = el('tbody');
    body.appendChild(row('First natural frequency', num('model.first_natural_frequency_hz', m.first_natural_frequency_hz, 1, 5, 'Hz'),
      'of the Galerkin model'));
    body.appendChild(row('Damping ratio \u03b6', num('model.damping_ratio', m.damping_ratio, 1, 5, ''),
      word('model.damping_kind', m.damping_kind, DAMPING[m.damping_kind](c))));
    const s = reply.structure;
    const table = el('table', {class: 'pw-table'}, [el('caption', {}, ['Structure ', 'error' in s ? null : verdict('structure.validity.ok', s.ok.validity.ok)]), body]);
    parts.structure.textContent = '';
    parts.structure.appendChild(table);
    if ('error' in s) {
      body.appendChild(row('Steady response', el('span', {class: 'pw-fail', text: s.error.message})));
      return;
    }
    const r = s.ok;
    body.appendChild(row('Tip amplitude', num('structure.tip_amplitude_m', r.tip_amplitude_m, 1e3, 4, 'mm'),
      word('structure.method', r.method, METHOD[r.method])));
    if (r.method === 'multiple_scales' && r.integration) {
      body.appendChild(row('\u2003time integration', num('structure.integration.first_harmonic_m', r.integration.first_harmonic_m, 1e3, 4, 'mm'),
        'from rest, first harmonic (a check of the expansion)'));
    } else if (r.method === 'time_integration' && r.mms_amplitude_m !== null) {
      body.appendChild(row('\u2003multiple scales', num('structure.mms_amplitude_m', r.mms_amplitude_m, 1e3, 4, 'mm'),
        'largest stable branch of Eq. (13), for comparison'));
    }
    r.other_stable_amplitudes_m.forEach((a, i) => body.appendChild(row(i === 0 ? 'Other stable state' : '', num(`structure.other_stable_amplitudes_m.${i}`, a, 1e3, 4, 'mm'),
      'coexists at this drive: which one is reached depends on the history')));
    body.appendChild(row('Flapping angle, tan\u2009\u03b2 = v(l)/l', num('structure.flapping_angle_tip_over_length_deg', r.flapping_angle_tip_over_length_deg, 1, 4, '\u00b0'),
      c.options.flapping_angle === 'tip_over_length' ? 'this configuration\u2019s reading (the paper\u2019s Fig. 9)' : 'the paper\u2019s reading'));
    body.appendChild(row('Flapping angle, chord to the tip', num('structure.flapping_angle_chord_deg', r.flapping_angle_chord_deg, 1, 4, '\u00b0'),
      c.options.flapping_angle === 'chord_angle' ? 'this configuration\u2019s reading (the inextensible wing)' : 'the inextensible wing\u2019s true tip'));
    body.appendChild(row('Largest slope of the wing', num('structure.tip_slope', r.tip_slope, 1, 4, ''), 'a \u00b7 max|\u03c6\u2032|'));
    const f = reply.model_form;
    if (f && 'error' in f) {
      body.appendChild(row('Better model form', el('span', {class: 'pw-fail', text: f.error.message})));
    } else if (f) {
      const better = f.ok.results[0];
      body.appendChild(row(`Tip amplitude, --model ${f.ok.form}`, el('span', {}, [
        el('span', {class: better.validity.ok ? 'pw-ok' : 'pw-fail', text: better.validity.ok ? '\u2713 ' : '\u2717 '}),
        el('span', {text: trimmedFixed(better.tip_amplitude_m * 1e3, 4) + '\u2009mm'})]),
        'the better form at the same voltage, with its convergence verdict; the lift flies on its tip'));
    }
  }

  function drawAero(reply) {
    parts.aero.textContent = '';
    const a = reply.aero;
    const body = el('tbody');
    const caption = el('caption', {}, ['Aerodynamics ', 'error' in a ? null : verdict('aero.validity.ok', a.ok.validity.ok)]);
    parts.aero.appendChild(el('table', {class: 'pw-table'}, [caption, body]));
    if ('error' in a) {
      body.appendChild(row('Lift and thrust', el('span', {class: 'pw-fail', text: a.error.message})));
      return;
    }
    const r = a.ok;
    const both = (key, n, g) => el('span', {}, [num(`aero.${key}_n`, n, 1, 4, 'N'), ' (', num(`aero.${key}_g`, g, 1, 4, 'g'), ')']);
    // What the reported lift counts: one wing, or (Eq. 24's factor two, as printed) already
    // the pair, so that "twice the reported" is then four wings' lift (the paper's payload
    // arithmetic). The option's meaning says which.
    const pair = /the pair/.test(r.span_integral);
    const reported = pair ? 'the pair (Eq. (24)\u2019s factor two)' : 'one wing';
    const doubled = pair ? 'four wings\u2019 worth: the pair doubled again, as the paper\u2019s payload arithmetic does' : 'the pair: twice one wing';
    body.appendChild(row(`Lift as reported: ${reported}`, both('lift', r.lift_n, r.lift_g), 'cycle average'));
    body.appendChild(row('Twice the reported lift', both('pair_lift', r.pair_lift_n, r.pair_lift_g), doubled));
    body.appendChild(row(`Thrust as reported: ${reported}`, num('aero.thrust_n', r.thrust_n, 1, 4, 'N'), 'cycle average'));
    body.appendChild(row('Twice the reported thrust', num('aero.pair_thrust_n', r.pair_thrust_n, 1, 4, 'N'), doubled));
    body.appendChild(row('Weight of the pair', num('model.pair_weight_g', reply.model.pair_weight_g, 1, 4, 'g'), 'two wings with their PZT (Table 2\u2019s masses)'));
    body.appendChild(row('Payload: twice the reported lift less the pair\u2019s weight', num('aero.payload_pair_g', r.payload_pair_g, 1, 4, 'g'),
      r.thrust_n < 0 ? 'a glide\u2019s margin: the mean thrust is negative, so no payload in level flight'
        : (r.payload_pair_g > 0 ? 'lift beyond the weight' : 'less lift than the weight')));
    body.appendChild(row('Reduced frequency k', num('aero.reduced_frequency', r.reduced_frequency, 1, 4, ''), 'c\u03c9/(2U)'));
    body.appendChild(row('Stalled part of the cycle', num('aero.stalled_fraction', r.stalled_fraction, 100, 3, '%'), 'where DeLaurier\u2019s criterion is exceeded'));
    parts.aero.appendChild(el('p', {class: 'pw-note'}, [`Aerodynamic configuration `, el('code', {text: r.aero_variant}),
      `: ${r.description}. Its reported lift is ${r.span_integral}.`]));
  }

  function checkRows(prefix, checks, body, meanings) {
    for (const k of checks) {
      body.appendChild(el('tr', {class: k.ok ? '' : 'pw-failed'}, [
        el('td', {}, [el('span', {class: k.ok ? 'pw-ok' : 'pw-fail', 'data-key': `${prefix}.${k.name}.ok`,
          'data-value': String(k.ok), text: k.ok ? '\u2713' : '\u2717'})]),
        el('td', {}, [el('code', {text: k.name}), k.ok ? null : el('div', {class: 'pw-note', text: meanings[k.name] || ''})]),
        el('td', {class: 'pw-right'}, [num(`${prefix}.${k.name}.value`, k.value, 1, 4, '')]),
        el('td', {class: 'pw-right'}, [k.ok ? '\u2264 ' : '> ', num(`${prefix}.${k.name}.limit`, k.limit, 1, 4, '')]),
      ]));
    }
  }

  function drawChecks(reply) {
    parts.checks.textContent = '';
    const body = el('tbody');
    const head = el('thead', {}, [el('tr', {}, ['', 'check (and, where it fails, what that means)', 'value', 'limit'].map(t => el('th', {text: t})))]);
    const s = reply.structure;
    const a = reply.aero;
    const meanings = Object.fromEntries((reply.checks || []).map(c => [c.name, c.meaning]));
    if ('ok' in s) {
      body.appendChild(el('tr', {class: 'pw-group'}, [el('td', {colspan: 4, text: 'the tip amplitude and the flapping angles'})]));
      checkRows('structure.validity.checks', s.ok.validity.checks, body, meanings);
    }
    if ('ok' in a) {
      body.appendChild(el('tr', {class: 'pw-group'}, [el('td', {colspan: 4, text: 'the lift, thrust and payload (also all of the above)'})]));
      checkRows('aero.aero_checks.checks', a.ok.aero_checks.checks, body, meanings);
    }
    parts.checks.appendChild(el('details', {open: true}, [
      el('summary', {text: 'Validity checks (the same as the command line\u2019s)'}),
      el('div', {class: 'table-wrapper'}, [el('table', {class: 'pw-table pw-checks-table'}, [head, body])]),
    ]));
  }

  function drawCommands(reply) {
    parts.commands.textContent = '';
    parts.commands.appendChild(el('p', {}, ['The same numbers natively (add ', el('code', {text: '--json'}),
      ' for every digit; from the repository, ', el('code', {text: 'cargo run --release --bin piezowing --'}), ' for ', el('code', {text: 'piezowing'}), '):']));
    for (const [key, what] of [['structure', 'tip amplitude, flapping angles, checks'], ['aero', 'lift, thrust, payload'],
      ['frequency_response', 'the curves of the chart']]) {
      const text = reply.commands[key];
      // One unbreakable span per argument: a long command wraps between arguments only.
      const words = text.split(' ').flatMap((w, i) => [i ? ' ' : null, el('span', {class: 'pw-word', text: w})]);
      const code = el('code', {'data-key': `commands.${key}`, 'data-value': text}, words);
      const copy = el('button', {type: 'button', class: 'pw-copy', text: 'copy', title: `copy: ${what}`,
        onclick: () => copyText(text, copy)});
      parts.commands.appendChild(el('div', {class: 'pw-command'}, [el('pre', {}, [code]), copy]));
    }
  }

  function copyText(text, button) {
    const done = ok => { button.textContent = ok ? 'copied' : 'select and copy'; setTimeout(() => { button.textContent = 'copy'; }, 1500); };
    if (navigator.clipboard && window.isSecureContext) {
      navigator.clipboard.writeText(text).then(() => done(true), () => done(false));
    } else {
      const area = el('textarea', {style: 'position:fixed;opacity:0'});
      area.value = text;
      document.body.appendChild(area);
      area.select();
      let ok = false;
      try { ok = document.execCommand('copy'); } catch (e) { ok = false; }
      area.remove();
      done(ok);
    }
  }

  // ------------------------------------------------------------------ the charts

  // What the chart needs from the layout, read before the redraw writes anything (a read after
  // a write would make the browser lay the page out in between).
  function measure() {
    const style = getComputedStyle(root);
    return {width: Math.max(320, parts.canvas.parentElement.clientWidth), fg: style.color, font: style.fontFamily};
  }

  // The current point as a file: the request, the command lines that reproduce it and every
  // result the module gave (the command line's JSON rows), as one JSON document.
  function exportPoint() {
    if (!lastReply || !('ok' in lastReply)) return;
    const r = lastReply.ok;
    const doc = {request: r.request, commands: r.commands, model: r.model, structure: r.structure,
      model_form: r.model_form, aero: r.aero, curves: curvesOf === redraws ? lastCurves : null,
      warnings: r.warnings};
    const blob = new Blob([JSON.stringify(doc, null, 2) + '\n'], {type: 'application/json'});
    const a = el('a', {href: URL.createObjectURL(blob), download: `piezowing-${r.configuration}-${r.voltage_v}V.json`});
    document.body.appendChild(a);
    a.click();
    a.remove();
  }

  // ------------------------------------------------------------------ one redraw

  function redraw() {
    const started = performance.now();
    const layout = measure();
    parts.messages.textContent = '';
    showFileValues();
    const sent = inputs();
    let reply;
    try {
      reply = call('piezowing_explore', JSON.stringify(sent));
    } catch (e) {
      // A trap of the module (a bug, never a bad input): report it and start a fresh instance.
      message('error', `The model stopped unexpectedly (${e}); it is being reloaded. Please report the inputs.`);
      root.dataset.state = 'trap';
      instantiate().catch(err => message('error', `The model could not be reloaded: ${err}`));
      return;
    }
    const computed = performance.now();
    redraws += 1;
    curvesToken += 1;
    lastReply = reply;
    // On a refused input the last results stay, dimmed: they belong to the last valid inputs.
    root.classList.toggle('pw-stale', 'error' in reply);
    if ('error' in reply) {
      message('error', `${reply.error.message} (the results below are those of the last valid inputs)`);
      root.dataset.state = 'error';
    } else {
      const r = reply.ok;
      for (const w of r.warnings) message('warning', `Warning: ${w}`);
      charts.drawChart(r, layout, {canvas: parts.canvas, legend: parts.legend, redraw: redraws});
      drawStructure(r);
      drawAero(r);
      drawChecks(r);
      drawCommands(r);
      scheduleCurves(r, layout);
      writeLink();
      root.dataset.state = 'ok';
    }
    const finished = performance.now();
    root.dataset.redraws = String(redraws);
    root.dataset.inputs = JSON.stringify(sent);
    root.dataset.computeMs = (computed - started).toFixed(2);
    root.dataset.redrawMs = (finished - started).toFixed(2);
    parts.status.textContent = `Computed by the WebAssembly module in ${(computed - started).toFixed(1)} ms, drawn in ${(finished - computed).toFixed(1)} ms.`;
  }

  // The lift curves just after the point is on the screen: two sweeps of cycle averages, most
  // of a redraw's work where the span is strip-integrated, so the point's numbers never wait
  // for them. The module flies them from the point it computed last; a newer redraw cancels a
  // pending request.
  function scheduleCurves(r, layout) {
    const token = curvesToken;
    const of = redraws;
    requestAnimationFrame(() => setTimeout(() => {
      if (token !== curvesToken) return;
      const started = performance.now();
      let c;
      try {
        wasm.piezowing_curves();
        c = lastModuleReply();
      } catch (e) {
        c = {error: {kind: 'model', message: `the model stopped unexpectedly (${e})`}};
      }
      lastCurves = c;
      curvesOf = of;
      charts.drawCurves(r, c, layout, {canvas: parts.curves, legend: parts.curvesLegend});
      const ms = performance.now() - started;
      root.dataset.curvesMs = ms.toFixed(2);
      root.dataset.curvesDrawn = String(of);
      parts.status.textContent += ` The lift curves: ${ms.toFixed(1)} ms after.`;
    }, 0));
  }

  // ------------------------------------------------------------------ start

  window.piezowingExplorer = {
    get reply() { return lastReply; },
    get redraws() { return redraws; },
    inputs,
  };

  if (!DATA || !WASM_BASE64) {
    root.textContent = 'The explorer\u2019s data or module did not load (configurations.js, module.js).';
    root.dataset.state = 'error';
    return;
  }
  buildLayout();
  startValues(state.configuration);
  readLink();
  boxes.form.value = state.form;
  let width = root.clientWidth;
  window.addEventListener('resize', () => {
    if (root.clientWidth !== width && lastReply && 'ok' in lastReply) { width = root.clientWidth; charts.drawChart(lastReply.ok, measure(), {canvas: parts.canvas, legend: parts.legend, redraw: redraws}); }
  });
  // After the first redraw, two more computations while the page is idle: the browser compiles
  // the module's busy functions with its optimising compiler once they have run a little, so
  // the reader's first change is as fast as the later ones.
  const warmUp = () => {
    for (let i = 0; i < 2; i++) {
      call('piezowing_explore', JSON.stringify(inputs()));
      wasm.piezowing_curves();
    }
  };
  instantiate().then(() => {
    redraw();
    (window.requestIdleCallback || (f => setTimeout(f, 50)))(warmUp);
  }, e => {
    message('error', `The WebAssembly module could not be started: ${e}`);
    root.dataset.state = 'error';
  });
})();
