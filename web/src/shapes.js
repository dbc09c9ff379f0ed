// Every assumption the client makes about the shapes of API responses and stream frames lives
// here, one shape per resource as api/openapi.yaml and api/schemas/*.json declare it (see
// docs/web.md); web/test/shapes.test.js checks every key read here against those files.
// Each function takes what the server sent and returns the one shape the rest of the client
// uses.

/**
 * The keys each function reads, by the schema that declares them (a JSON pointer into
 * openapi.yaml, or a schema file with an optional pointer into it): the unit tests check that
 * every one is declared there.
 */
export const kReads = {
  '#/components/schemas/RobotList/properties/robots/items': ['id', 'name', 'description'],
  '#/components/schemas/SceneList/properties/scenes/items': ['id', 'name', 'description', 'robot'],
  '#/components/schemas/ParamSpec': ['name', 'type', 'default', 'min', 'max', 'doc', 'unit', 'choices'],
  '#/components/schemas/AlgorithmList/properties/algorithms/items': ['name', 'kind', 'summary', 'params'],
  '#/components/schemas/Run': ['id', 'status', 'kind', 'algorithm', 'scene', 'robot', 'label', 'seed', 'params',
                               'budget', 'created_at', 'stop_reason', 'metrics', 'error', 'progress'],
  '#/components/schemas/RunList': ['runs', 'next_cursor'],
  '#/components/schemas/ExperimentList': ['experiments', 'next_cursor'],
  '#/components/schemas/Experiment': ['id', 'label', 'status', 'definition', 'progress', 'error', 'created_at',
                                      'started_at', 'finished_at'],
  '#/components/schemas/Experiment/properties/definition': ['algorithms', 'scenes', 'seeds', 'budgets', 'energy_unit',
                                                            'params'],
  '#/components/schemas/Experiment/properties/progress': ['done', 'total'],
  '#/components/schemas/Trace': ['samples'],
  '#/components/schemas/Trace/properties/samples/items': ['step', 't', 'energy', 'explored_m3', 'unknown_m3'],
  '#/components/schemas/Trajectory/properties/samples/items': ['t', 'q'],
  '#/components/schemas/VoxelList': ['resolution_m', 'voxels'],
  '#/components/schemas/PlanResult': ['found', 'status', 'path', 'ista', 'ed', 'energy', 'admissible', 'duration_s',
                                      'planning_time_s', 'tree_size', 'iterations'],
  'problem.schema.json': ['status', 'code', 'title', 'detail', 'errors'],
  'problem.schema.json#/properties/errors/items': ['path', 'message'],
  'experiment_results.schema.json': ['definition', 'curves', 'runs', 'figures', 'reference_volume'],
  'experiment_results.schema.json#/properties/curves/items': ['algorithm', 'scene', 'points', 'stop_reasons'],
  'experiment_results.schema.json#/properties/curves/items/properties/points/items': ['budget', 'energy', 'mean', 'std',
                                                                                       'ci95', 'n'],
  'experiment_results.schema.json#/properties/runs/items': ['algorithm', 'scene', 'seed', 'stop_reason', 'steps',
                                                            'energy', 'time_s', 'explored'],
  'experiment_results.schema.json#/properties/figures/items': ['name', 'reproduces', 'scene'],
  'stream.schema.json#/$defs/hello': ['type', 'seq', 'protocol', 'run_id', 'robot', 'scene', 'map'],
  'stream.schema.json#/$defs/hello/properties/map': ['resolution_m', 'min', 'max'],
  'stream.schema.json#/$defs/status': ['status'],
  'stream.schema.json#/$defs/robot': ['t', 'q'],
  'stream.schema.json#/$defs/metrics': ['t', 'step', 'energy', 'volumes', 'predicted_gain_m3', 'obtained_gain_m3'],
  'stream.schema.json#/$defs/volumes': ['explored_m3', 'unknown_m3'],
  'stream.schema.json#/$defs/plan': ['path'],
  'stream.schema.json#/$defs/finished': ['reason', 'message', 'steps', 't', 'energy', 'volumes'],
  'stream.schema.json#/$defs/snapshot': ['status', 'robot', 'metrics', 'finished'],
};

/** The array under `key` of a list response ({robots|scenes|algorithms|runs|experiments: [...]}). */
export function listItems(body, key) {
  return body && Array.isArray(body[key]) ? body[key] : [];
}

/** The cursor of the next page of a list (`next_cursor`), or null. */
export function nextCursor(body) {
  return (body && body.next_cursor) || null;
}

/** A robot or scene summary in a list: {id, name, description, robot (scenes only)}. */
export function summary(item) {
  return { id: String(item.id), name: item.name || String(item.id), description: item.description || '',
           robot: item.robot || '' };
}

/** A parameter of an algorithm (ParamSpec): {name, type: int|double|bool|string, default, min, max, doc, unit, choices}. */
export function param(p) {
  return {
    name: p.name,
    type: p.type,
    default: p.default,
    min: p.min ?? null,
    max: p.max ?? null,
    doc: p.doc || '',
    unit: p.unit || '',
    choices: p.choices || null,
  };
}

/** An algorithm: {name, kind (exploration|coverage), title, doc, params}. */
export function algorithm(a) {
  return { name: a.name, kind: a.kind, title: a.name, doc: a.summary || '', params: (a.params || []).map(param) };
}

/** An error path as the server sends it ("obstacles[2].radius") in dotted form ("obstacles.2.radius"). */
export function fieldPath(path) {
  return path ? String(path).replace(/\[(\d+)\]/g, '.$1') : '';
}

/** An RFC 9457 problem: {status, code, title, detail, errors: [{path (dotted), message}]}. */
export function problem(body, status) {
  const b = body && typeof body === 'object' ? body : {};
  return {
    status: b.status || status,
    code: b.code || '',
    title: b.title || `HTTP ${status}`,
    detail: b.detail || '',
    errors: (b.errors || []).map((e) => ({ path: fieldPath(e.path), message: e.message || '' })),
  };
}

function num(x) {
  return typeof x === 'number' && Number.isFinite(x) ? x : null;
}

/**
 * Metrics in the client's form: time t [s], step, energy [N²·m²·s], explored and unknown
 * volume [m³], predicted and obtained gain of the step [m³]; null where not given.
 */
function metricsOf({ t = null, step = null, energy = null, explored = null, unknown = null, predictedGain = null,
                     obtainedGain = null }) {
  return { t: num(t), step: num(step), energy: num(energy), explored: num(explored), unknown: num(unknown),
           predictedGain: num(predictedGain), obtainedGain: num(obtainedGain) };
}

/**
 * A stream `metrics`, `finished` or snapshot `metrics` object: energy and volumes (under
 * `volumes`, *_m3) come in separate frames, so either may be missing.
 */
export function metrics(m) {
  const s = m || {};
  const v = s.volumes || {};
  return metricsOf({ t: s.t, step: s.step ?? s.steps, energy: s.energy, explored: v.explored_m3, unknown: v.unknown_m3,
                     predictedGain: s.predicted_gain_m3, obtainedGain: s.obtained_gain_m3 });
}

/**
 * A run's `metrics` as its algorithm reports them: exploration {explored_m3, unknown_m3,
 * energy, time_s, steps}, coverage {covered_m3, energy, time_s, ...}; explored is the covered
 * volume of a coverage run.
 */
export function runMetrics(m) {
  const s = m || {};
  return metricsOf({ t: s.time_s, step: s.steps, energy: s.energy, explored: s.explored_m3 ?? s.covered_m3,
                     unknown: s.unknown_m3 });
}

/** A run resource: {id, status, kind, algorithm, scene, robot, label, seed, params, budget, created, stopReason, error, progress, metrics}. */
export function run(r) {
  return {
    id: String(r.id),
    status: r.status,
    kind: r.kind,
    algorithm: r.algorithm || '',
    scene: r.scene || '',
    robot: r.robot || '',
    label: r.label || '',
    seed: r.seed ?? null,
    params: r.params || {},
    budget: r.budget || {},
    created: r.created_at || '',
    stopReason: r.stop_reason || '',
    error: r.error || '',
    progress: num(r.progress),
    metrics: runMetrics(r.metrics),
  };
}

/**
 * An experiment resource: {id, label, status, definition {algorithms, scenes, seeds, budgets,
 * energyUnit, params}, done, total, error, created, started, finished}.
 */
export function experiment(e) {
  const d = e.definition || {};
  const p = e.progress || {};
  return {
    id: String(e.id),
    label: e.label || '',
    status: e.status,
    definition: { algorithms: d.algorithms || [], scenes: d.scenes || [], seeds: d.seeds || [], budgets: d.budgets || [],
                  energyUnit: num(d.energy_unit), params: d.params || {} },
    done: p.done ?? 0,
    total: p.total ?? 0,
    error: e.error || '',
    created: e.created_at || '',
    started: e.started_at || '',
    finished: e.finished_at || '',
  };
}

/**
 * The results of an experiment (results.json): curves [{algorithm, scene, stopReasons, points:
 * [{budget, energy [N²·m²·s], mean, std, ci95 [m³], n}]}], runs [{algorithm, scene, seed,
 * stopReason, steps, energy, time [s], explored [m³]}], figures [{name, reproduces, scene}],
 * referenceVolume {scene: m³}, definition.
 */
export function experimentResults(r) {
  return {
    definition: r.definition || {},
    referenceVolume: r.reference_volume || {},
    curves: (r.curves || []).map((c) => ({
      algorithm: c.algorithm, scene: c.scene, stopReasons: c.stop_reasons || {},
      points: (c.points || []).map((p) => ({ budget: num(p.budget), energy: num(p.energy), mean: num(p.mean),
                                             std: num(p.std), ci95: num(p.ci95), n: p.n ?? 0 })),
    })),
    runs: (r.runs || []).map((x) => ({ algorithm: x.algorithm, scene: x.scene, seed: x.seed, stopReason: x.stop_reason,
                                      steps: x.steps, energy: num(x.energy), time: num(x.time_s),
                                      explored: num(x.explored) })),
    figures: (r.figures || []).map((f) => ({ name: f.name, reproduces: f.reproduces || '', scene: f.scene || '' })),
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
export const kTerminal = new Set(['succeeded', 'failed', 'canceled', 'interrupted']);

/** GET /runs/{id}/trace ({run_id, samples: [{step, t, energy, explored_m3, unknown_m3}]}) as columns {t, energy, explored, unknown, step}. */
export function trace(body) {
  const out = { t: [], energy: [], explored: [], unknown: [], step: [] };
  for (const r of (body && body.samples) || []) {
    out.t.push(num(r.t));
    out.energy.push(num(r.energy));
    out.explored.push(num(r.explored_m3));
    out.unknown.push(num(r.unknown_m3));
    out.step.push(num(r.step));
  }
  return out;
}

/**
 * GET /runs/{id}/map?format=voxels {resolution_m, voxels: [[x, y, z, state]...]} as
 * {resolution, frame} with the frame in decodeVoxelFrame's form.
 */
export function voxelList(body) {
  const list = body.voxels || [];
  const keys = new Uint16Array(3 * list.length);
  const states = new Uint8Array(list.length);
  list.forEach((v, i) => {
    keys[3 * i] = v[0];
    keys[3 * i + 1] = v[1];
    keys[3 * i + 2] = v[2];
    states[i] = v[3];
  });
  return { resolution: body.resolution_m, frame: { kind: 2, seq: 0, count: list.length, keys, states } };
}

/** GET /runs/{id}/trajectory {run_id, samples: [{t, q}]} as [{t [s], q [rad]}]. */
export function trajectory(body) {
  return ((body && body.samples) || []).map((x) => ({ t: x.t, q: x.q }));
}

/** Joint samples [{t [s], q [rad]}] of a stream `robot` frame (t: [...], q: [[...]...]). */
export function robotSamples(f) {
  return (f.t || []).map((t, i) => ({ t, q: f.q[i] }));
}

/**
 * One text frame of the stream (stream.schema.json) as {type, seq, ...}: hello {runId,
 * robot, scene, resolution, bounds}, status {status}, robot {samples}, metrics {metrics},
 * plan {path: [q...]}, finished {reason, message, metrics}, snapshot {status, metrics,
 * samples, finished}, resync {}; anything else is {type: 'unknown'}.
 */
export function streamEvent(text) {
  let f;
  try {
    f = JSON.parse(text);
  } catch (e) {
    return { type: 'invalid', error: String(e) };
  }
  const { type } = f;
  const seq = f.seq ?? null;
  switch (type) {
    case 'hello':
      return { type, seq, protocol: f.protocol, runId: String(f.run_id), robot: f.robot, scene: f.scene,
               resolution: f.map.resolution_m, bounds: { min: f.map.min, max: f.map.max } };
    case 'status':
      return { type, seq, status: f.status };
    case 'robot':
      return { type, seq, samples: robotSamples(f) };
    case 'metrics':
      return { type, seq, metrics: metrics(f) };
    case 'plan':
      return { type, seq, path: f.path || [] };
    case 'finished':
      return { type, seq, reason: f.reason || '', message: f.message || '', metrics: metrics(f) };
    case 'snapshot':
      // The state so far, sent after hello/resync and before the snapshot's voxel frame.
      return { type, seq, status: f.status, metrics: metrics(f.metrics),
               samples: f.robot ? [{ t: f.robot.t, q: f.robot.q }] : [],
               finished: f.finished && { reason: f.finished.reason || '', message: f.finished.message || '' } };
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
  return {
    found: r.found,
    status: r.status,
    path: r.path || [],
    ista: num(r.ista),
    ed: num(r.ed),
    energy: num(r.energy),
    admissible: typeof r.admissible === 'boolean' ? r.admissible : null,
    duration: num(r.duration_s),
    planningTime: num(r.planning_time_s),
    treeSize: num(r.tree_size),
    iterations: num(r.iterations),
  };
}

/** A mesh obstacle's triangles ({mesh: {vertices, triangles}}) as a flat [x, y, z, ...] array, 9 numbers per triangle. */
export function meshTriangles(o) {
  const out = [];
  const { vertices = [], triangles = [] } = o.mesh || {};
  for (const t of triangles) for (const i of t) out.push(...vertices[i]);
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
