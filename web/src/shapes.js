// Every assumption the client makes about the shapes of API responses and stream frames lives
// here (the contract is api/openapi.yaml; see docs/web.md). Each function takes what the server
// sent and returns the one shape the rest of the client uses, tolerating the documented
// alternatives (a bare array or an {items} envelope, JSON pointers or dotted paths).

/** A list response: a bare array, or an envelope {items|robots|scenes|algorithms|runs: [...]}. */
export function listItems(body, key) {
  if (Array.isArray(body)) return body;
  if (body && Array.isArray(body[key])) return body[key];
  if (body && Array.isArray(body.items)) return body.items;
  return [];
}

/** The cursor of the next page of a list, or null. */
export function nextCursor(body) {
  return (body && (body.next_cursor || body.next || body.cursor)) || null;
}

/** A robot or scene summary in a list: {id, name, description}. */
export function summary(item) {
  if (typeof item === 'string') return { id: item, name: item, description: '' };
  return { id: String(item.id), name: item.name || String(item.id), description: item.description || '' };
}

/** Parameter types the form knows; anything else is shown as a text field. */
const kParamTypes = new Set(['int', 'double', 'bool', 'string', 'enum']);

/**
 * A parameter of an algorithm: {name, type: int|double|bool|string|enum, default, min, max,
 * doc, unit, choices}. "integer"/"number"/"float"/"boolean" are read as int/double/bool.
 */
export function param(p) {
  const aliases = { integer: 'int', number: 'double', float: 'double', boolean: 'bool' };
  let type = aliases[p.type] || p.type || 'double';
  if (!kParamTypes.has(type)) type = 'string';
  const range = Array.isArray(p.range) ? p.range : [];
  return {
    name: p.name,
    type,
    default: p.default,
    min: p.min ?? range[0] ?? null,
    max: p.max ?? range[1] ?? null,
    doc: p.doc || p.description || '',
    unit: p.unit || '',
    choices: p.choices || p.enum || null,
  };
}

/** An algorithm: {name, kind, title, doc, params}; kind is exploration|coverage|planner|cost. */
export function algorithm(a) {
  return {
    name: a.name || a.id,
    kind: a.kind || a.category || 'exploration',
    title: a.title || a.label || a.name || a.id,
    doc: a.doc || a.summary || a.description || '',
    params: (a.params || a.parameters || []).map(param),
  };
}

/** Converts an error path (JSON pointer "/params/K" or dotted "params.K") to dotted form. */
export function fieldPath(path) {
  if (!path) return '';
  let p = String(path);
  if (p.startsWith('#')) p = p.slice(1);
  if (p.startsWith('/')) p = p.slice(1).split('/').map((s) => s.replace(/~1/g, '/').replace(/~0/g, '~')).join('.');
  return p.replace(/\[(\d+)\]/g, '.$1');
}

/** An RFC 9457 problem: {status, code, title, detail, errors: [{path (dotted), message}]}. */
export function problem(body, status) {
  const b = body && typeof body === 'object' ? body : {};
  return {
    status: b.status || status,
    code: b.code || '',
    title: b.title || `HTTP ${status}`,
    detail: b.detail || '',
    errors: (b.errors || []).map((e) => ({ path: fieldPath(e.path || e.pointer), message: e.message || e.detail || '' })),
  };
}

function num(x) {
  return typeof x === 'number' && Number.isFinite(x) ? x : null;
}

/**
 * Metrics of a run, a trace sample or a stream `metrics`/`finished` frame: time t [s], step,
 * energy [J], explored and unknown volume [m³] (top level or under `volumes`, with or without
 * the `_m3` suffix), predicted and obtained gain of the step [m³]. Missing values are null: the
 * stream sends energy and volumes in separate `metrics` frames.
 */
export function metrics(m) {
  const s = m || {};
  const v = s.volumes || {};
  return {
    t: num(s.t ?? s.time ?? s.wall_time),
    step: num(s.step ?? s.steps),
    energy: num(s.energy ?? s.energy_spent ?? s.energy_J),
    explored: num(s.explored_m3 ?? s.explored_volume ?? s.explored ?? v.explored_m3 ?? v.explored),
    unknown: num(s.unknown_m3 ?? s.unknown_volume ?? s.unknown ?? v.unknown_m3 ?? v.unknown),
    predictedGain: num(s.predicted_gain_m3 ?? s.predicted_gain ?? (s.gain && s.gain.predicted)),
    obtainedGain: num(s.obtained_gain_m3 ?? s.obtained_gain ?? (s.gain && s.gain.obtained)),
  };
}

/** A run resource: {id, status, kind, algorithm, scene, robot, label, seed, stopReason, metrics}. */
export function run(r) {
  return {
    id: String(r.id),
    status: r.status || 'unknown',
    kind: r.kind || 'exploration',
    algorithm: r.algorithm || '',
    scene: r.scene || '',
    robot: r.robot || '',
    label: r.label || '',
    seed: r.seed ?? null,
    created: r.created || r.created_at || '',
    stopReason: r.stop_reason || r.reason || (r.result && r.result.reason) || '',
    metrics: metrics(r.metrics || r.progress),
  };
}

const kStopReasons = {
  time_budget: 'the motion-time budget T_max is spent',
  energy_budget: 'the energy budget J_max is spent',
  max_iterations: 'the iteration limit is reached',
  no_informative_configuration: 'no reachable view promises more than min_gain: explored as far as it can',
  no_valid_start: 'the start configuration is not valid',
  canceled: 'canceled',
  failed: 'failed',
};

/** A stop reason in words for the page ('' when unknown). */
export function stopReasonText(reason) {
  return kStopReasons[reason] || '';
}

/** Terminal run states. */
export const kTerminal = new Set(['succeeded', 'failed', 'canceled', 'cancelled', 'interrupted']);

/**
 * A run trace as columns {t, energy, explored, unknown, step} of equal length. Accepts
 * columns ({t: [...], energy: [...]}), rows ([{t, energy, ...}]) or {samples|rows: [...]}.
 */
export function trace(body) {
  let rows = Array.isArray(body) ? body : body && (body.samples || body.rows || body.trace);
  const out = { t: [], energy: [], explored: [], unknown: [], step: [] };
  if (!rows && body && Array.isArray(body.t)) {
    const n = body.t.length;
    rows = [];
    for (let i = 0; i < n; ++i) {
      rows.push({ t: body.t[i], energy: (body.energy || body.energy_spent || [])[i],
                  explored_volume: (body.explored_volume || body.explored || [])[i],
                  unknown_volume: (body.unknown_volume || body.unknown || [])[i],
                  step: (body.step || [])[i] });
    }
  }
  for (const r of rows || []) {
    const m = metrics(r);
    out.t.push(m.t);
    out.energy.push(m.energy);
    out.explored.push(m.explored);
    out.unknown.push(m.unknown);
    out.step.push(m.step);
  }
  return out;
}

/**
 * GET /runs/{id}/map?format=voxels {resolution_m, voxels: [[x, y, z, state]...]} as
 * {resolution, frame} with the frame in decodeVoxelFrame's form.
 */
export function voxelList(body) {
  const list = (body && body.voxels) || [];
  const keys = new Uint16Array(3 * list.length);
  const states = new Uint8Array(list.length);
  list.forEach((v, i) => {
    keys[3 * i] = v[0];
    keys[3 * i + 1] = v[1];
    keys[3 * i + 2] = v[2];
    states[i] = v[3];
  });
  return { resolution: body.resolution_m ?? body.resolution ?? 0.05,
           frame: { kind: 2, seq: 0, count: list.length, keys, states } };
}

/** Joint samples [{t [s], q [rad]}] of a `robot` frame ({samples}, or {t, q} arrays). */
export function jointSamples(f) {
  if (Array.isArray(f.samples)) {
    return f.samples.map((s) => (Array.isArray(s) ? { t: s[0], q: s.slice(1) } : { t: s.t, q: s.q }));
  }
  if (Array.isArray(f.t) && Array.isArray(f.q)) return f.t.map((t, i) => ({ t, q: f.q[i] }));
  if (Array.isArray(f.q)) return [{ t: f.t ?? 0, q: f.q }];
  return [];
}

/**
 * One text frame of the stream as {type, seq, ...}: hello {runId, robot, scene, resolution,
 * bounds}, status {status}, robot {samples}, metrics {metrics}, plan {path: [q...]},
 * finished {reason, metrics}, snapshot {status, metrics, samples, finished}, resync {};
 * anything else is {type: 'unknown'}.
 */
export function streamEvent(text) {
  let f;
  try {
    f = JSON.parse(text);
  } catch (e) {
    return { type: 'invalid', error: String(e) };
  }
  const type = f.type || f.op || f.event;
  const seq = f.seq ?? null;
  const data = f.data && typeof f.data === 'object' ? { ...f, ...f.data } : f;
  switch (type) {
    case 'hello': {
      const map = data.map || {};
      return {
        type, seq,
        protocol: data.protocol ?? data.version ?? 1,
        runId: String(data.run_id ?? data.run ?? ''),
        session: data.session_id ?? data.session ?? null,
        robot: data.robot || '',
        scene: data.scene || '',
        resolution: map.resolution_m ?? map.resolution ?? data.resolution ?? 0.05,
        bounds: map.bounds || (map.min && { min: map.min, max: map.max }) || null,
      };
    }
    case 'status':
      return { type, seq, status: data.status || '', detail: data.detail || '' };
    case 'robot':
      return { type, seq, samples: jointSamples(data) };
    case 'metrics':
      return { type, seq, metrics: metrics(data.metrics || data) };
    case 'plan':
      return { type, seq, path: data.path || data.waypoints || [] };
    case 'finished':
      return { type, seq, reason: data.reason || data.stop_reason || '', status: data.status || '',
               message: data.message || '', metrics: metrics(data.metrics || data) };
    case 'snapshot': {
      // The state so far, sent after hello/resync and before the snapshot's voxel frame.
      const fin = data.finished && typeof data.finished === 'object' ? data.finished : null;
      return { type, seq, status: data.status || '', metrics: metrics(data.metrics || {}),
               samples: data.robot ? jointSamples(data.robot) : [],
               finished: fin && { reason: fin.reason || '', message: fin.message || '' } };
    }
    case 'resync':
      return { type, seq };
    default:
      return { type: 'unknown', seq, raw: f };
  }
}

/**
 * The result of POST /plans (the keys of `tauex plan --json`): {found, status, path: [q...],
 * ista [N²·m²·s], ed [rad], energy [N²·m²·s] (true energy of the simulated execution),
 * admissible, duration [s], planningTime [s], treeSize, iterations}. Costs are null when no
 * path was found.
 */
export function planResult(r) {
  const costs = r.costs || {};
  const path = r.path || r.waypoints || [];
  const found = typeof r.found === 'boolean' ? r.found : path.length > 0;
  return {
    found,
    status: r.status || (found ? 'solved' : 'no_path'),
    path,
    ista: num(r.ista ?? r.ista_cost ?? costs.ista),
    ed: num(r.ed ?? r.euclidean ?? costs.ed),
    energy: num(r.energy ?? r.true_energy ?? costs.energy),
    admissible: typeof r.admissible === 'boolean' ? r.admissible : null,
    duration: num(r.duration_s ?? r.duration ?? r.execution_time),
    planningTime: num(r.planning_time_s ?? r.planning_time ?? r.timing?.planning),
    treeSize: num(r.tree_size),
    iterations: num(r.iterations),
  };
}

/** Scene obstacles' mesh triangles as a flat [x, y, z, ...] array, 9 numbers per triangle. */
export function meshTriangles(o) {
  const out = [];
  const verts = o.vertices || (o.mesh && o.mesh.vertices);
  const tris = o.triangles || (o.mesh && o.mesh.triangles) || [];
  for (const t of tris) {
    if (verts && typeof t[0] === 'number') {
      for (const i of t) out.push(...verts[i]);
    } else if (Array.isArray(t[0])) {
      for (const p of t) out.push(...p);
    }
  }
  return out;
}

/** The safe region of a scene {center [m], radius [m]}, defaulting to the robot's ball at the base. */
export function safeRegion(scene, robot) {
  if (scene.safe_region && scene.safe_region.center) return scene.safe_region;
  const center = (scene.base && scene.base.xyz) || [0, 0, 0];
  return { center, radius: (scene.safe_region && scene.safe_region.radius) || (robot && robot.safe_region_radius) || 0.3 };
}

/** Body of POST /runs. */
export function runRequest({ kind, robot, scene, algorithm, params, budget, seed, label }) {
  const body = { kind, robot, scene, algorithm, params, budget, seed };
  if (label) body.label = label;
  return body;
}

/** Body of POST /plans; cost is "ista" (τ-RRT*) or "ed" (d-RRT*). */
export function planRequest({ robot, scene, start, goal, cost, iterations, seed }) {
  return { robot, scene, start, goal, planner: 'rrt_star', cost, iterations, seed };
}
