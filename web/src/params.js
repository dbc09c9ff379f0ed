// Reading and checking algorithm parameters typed into the generated form, before the server
// checks them again (its problem+json errors name the same dotted paths: "params.K").

/** Default values {name: value} of an algorithm's parameters. */
export function defaults(algorithm) {
  const out = {};
  for (const p of algorithm.params) out[p.name] = p.default ?? (p.type === 'bool' ? false : null);
  return out;
}

/**
 * Converts the text of a form field to the parameter's type. Returns {value} or {error}.
 * Booleans come from checkboxes (true/false), numbers from text.
 */
export function coerce(p, raw) {
  if (p.type === 'bool') return { value: raw === true || raw === 'true' };
  if (p.type === 'string' || p.type === 'enum') {
    if (p.choices && !p.choices.includes(raw)) return { error: `must be one of ${p.choices.join(', ')}` };
    return { value: String(raw) };
  }
  const text = String(raw).trim();
  if (text === '') return { error: 'required' };
  const v = Number(text);
  if (!Number.isFinite(v)) return { error: 'must be a number' };
  if (p.type === 'int' && !Number.isInteger(v)) return { error: 'must be an integer' };
  if (p.min !== null && p.min !== undefined && v < p.min) return { error: `must be ≥ ${p.min}` };
  if (p.max !== null && p.max !== undefined && v > p.max) return { error: `must be ≤ ${p.max}` };
  return { value: v };
}

/**
 * Reads every parameter from raw field values {name: text|bool}. Returns {values, errors},
 * errors as [{path: "params.NAME", message}].
 */
export function read(algorithm, raw) {
  const values = {};
  const errors = [];
  for (const p of algorithm.params) {
    const r = coerce(p, raw[p.name] ?? p.default ?? '');
    if (r.error) errors.push({ path: `params.${p.name}`, message: r.error });
    else values[p.name] = r.value;
  }
  return { values, errors };
}

/** Checks the budget: energy_max [J] and time_max [s] positive numbers (empty = no limit). */
export function readBudget(energyText, timeText) {
  const budget = {};
  const errors = [];
  for (const [key, text] of [['energy_max', energyText], ['time_max', timeText]]) {
    const t = String(text ?? '').trim();
    if (t === '') continue;
    const v = Number(t);
    if (!Number.isFinite(v) || v <= 0) errors.push({ path: `budget.${key}`, message: 'must be a positive number' });
    else budget[key] = v;
  }
  return { budget, errors };
}
