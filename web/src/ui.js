// Small DOM helpers shared by the panels.

/** Unit of energy throughout tauex: ∫τᵀτ dt of the simulated execution (squared torque × time). */
export const kEnergyUnit = 'N²·m²·s';

/** Creates an element: el('div', {class: 'x', onclick}, child, 'text', ...). */
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (k === 'class') e.className = v;
    else if (k in e && typeof v !== 'string') e[k] = v;
    else e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined && c !== false) e.append(c);
  return e;
}

/** A labelled form field whose errors show under it; `path` names it for server errors. */
export function field(label, input, { path, help, unit } = {}) {
  const error = el('span', { class: 'error' });
  const isCheck = input.type === 'checkbox';
  const f = el('label', { class: isCheck ? 'field check' : 'field', 'data-path': path },
    isCheck ? input : null,
    el('span', {}, label, unit ? ` [${unit}]` : ''),
    isCheck ? null : input,
    help ? el('small', {}, help) : null,
    error);
  f.setError = (msg) => {
    error.textContent = msg || '';
    f.classList.toggle('invalid', Boolean(msg));
  };
  return f;
}

/** A <select> of {value, label} options. */
export function select(options, value, onchange) {
  const s = el('select', { onchange });
  for (const o of options) s.append(el('option', { value: o.value }, o.label));
  if (value !== undefined) s.value = value;
  return s;
}

/**
 * Shows errors [{path, message}] next to the fields of `root` whose data-path they name; the
 * rest go to `fallback` (an element). Clears old errors first.
 */
export function showFieldErrors(root, errors, fallback) {
  for (const f of root.querySelectorAll('[data-path]')) f.setError && f.setError('');
  const unplaced = [];
  for (const e of errors) {
    let f = null;
    for (let p = e.path; p && !f; p = p.includes('.') ? p.slice(0, p.lastIndexOf('.')) : '') {
      f = root.querySelector(`[data-path="${CSS.escape(p)}"]`);
    }
    if (f && f.setError) f.setError(e.message);
    else unplaced.push(e.path ? `${e.path}: ${e.message}` : e.message);
  }
  if (fallback) {
    fallback.textContent = unplaced.join('; ');
    fallback.hidden = unplaced.length === 0;
  }
}

/** A message box (class bad|info); set text '' to hide. */
export function message(kind = 'bad') {
  const m = el('div', { class: `message ${kind}` });
  m.hidden = true;
  m.show = (text, k = kind) => {
    m.className = `message ${k}`;
    m.textContent = text || '';
    m.hidden = !text;
  };
  return m;
}

/** Formats a number with a few significant digits, '–' for null. */
export function fmt(x, digits = 3) {
  if (x === null || x === undefined || !Number.isFinite(x)) return '–';
  const a = Math.abs(x);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return x.toExponential(digits - 1);
  return Number(x.toPrecision(digits)).toString();
}
