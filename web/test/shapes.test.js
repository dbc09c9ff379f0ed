import { test } from 'node:test';
import assert from 'node:assert/strict';

import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import YAML from 'yaml';

import * as shapes from '../src/shapes.js';
import * as params from '../src/params.js';

// The contract the shapes are checked against: api/openapi.yaml and api/schemas/*.json.
const apiDir = fileURLToPath(new URL('../../api/', import.meta.url));
const spec = YAML.parse(readFileSync(`${apiDir}openapi.yaml`, 'utf8'));
const schemaFile = (f) => JSON.parse(readFileSync(`${apiDir}schemas/${f}`, 'utf8'));

/** The schema at a kReads key ('#/pointer' into the spec, or 'file.json#/pointer'), $refs followed. */
function schemaAt(key) {
  const [file, pointer = ''] = key.startsWith('#') ? ['', key.slice(1)] : key.split('#');
  let doc = file ? schemaFile(file) : spec;
  let node = doc;
  const walk = (p) => {
    for (const part of p.split('/').filter(Boolean)) {
      node = node[part.replace(/~1/g, '/').replace(/~0/g, '~')];
      assert.ok(node !== undefined, `${key}: no ${part}`);
      while (node.$ref) {
        const [f, ptr = ''] = node.$ref.startsWith('#') ? ['', node.$ref.slice(1)] : node.$ref.replace('./schemas/', '').split('#');
        if (f) doc = schemaFile(f);
        node = doc;
        walk(ptr);
      }
    }
  };
  walk(pointer);
  return node;
}

test('every key the shapes read is declared by the contract', () => {
  for (const [key, names] of Object.entries(shapes.kReads)) {
    const s = schemaAt(key);
    const props = Object.keys(s.properties || {});
    for (const n of names) assert.ok(props.includes(n), `${key} declares no ${n} (it has ${props.join(', ')})`);
  }
});

test('lists read their envelope; the next cursor is next_cursor', () => {
  assert.deepEqual(shapes.listItems({ robots: [3] }, 'robots'), [3]);
  assert.deepEqual(shapes.listItems(null, 'robots'), []);
  assert.equal(shapes.nextCursor({ runs: [], next_cursor: '12' }), '12');
  assert.equal(shapes.nextCursor({ runs: [], next_cursor: null }), null);
});

test('error paths become dotted field names', () => {
  assert.equal(shapes.fieldPath('params.K'), 'params.K');
  assert.equal(shapes.fieldPath('obstacles[2].radius'), 'obstacles.2.radius');
  const p = shapes.problem({ type: 'urn:tauex:problem:invalid_parameter', title: 'Invalid parameter', status: 422,
                             detail: '', code: 'invalid_parameter', errors: [{ path: 'params.K', message: 'must be ≤ 10000' }] }, 422);
  assert.equal(p.status, 422);
  assert.equal(p.code, 'invalid_parameter');
  assert.deepEqual(p.errors, [{ path: 'params.K', message: 'must be ≤ 10000' }]);
  assert.equal(shapes.problem(null, 502).title, 'HTTP 502');
});

test('algorithm parameters keep type, default, range, doc and unit', () => {
  const a = shapes.algorithm({ name: 'exp_tau_rrt_star', kind: 'exploration', summary: 'Algorithm 5', params: [
    { name: 'K', type: 'int', default: 500, min: 10, max: 10000, doc: 'iterations', unit: '' },
    { name: 'lambda', type: 'double', default: 0.5, min: 0, max: 1, doc: '', unit: '1/J' },
    { name: 'reuse', type: 'bool', default: true, doc: '', unit: '' },
  ] });
  assert.equal(a.doc, 'Algorithm 5');
  assert.equal(a.kind, 'exploration');
  assert.deepEqual(a.params.map((p) => p.type), ['int', 'double', 'bool']);
  assert.equal(a.params[1].min, 0);
  assert.equal(a.params[1].max, 1);
  assert.equal(a.params[1].unit, '1/J');
  assert.equal(a.params[2].min, null);
  assert.deepEqual(params.defaults(a), { K: 500, lambda: 0.5, reuse: true });
  const bad = params.read(a, { K: '2.5', lambda: '3', reuse: false });
  assert.deepEqual(bad.errors.map((e) => e.path), ['params.K', 'params.lambda']);
  const ok = params.read(a, { K: '200', lambda: '0.25', reuse: false });
  assert.deepEqual(ok, { values: { K: 200, lambda: 0.25, reuse: false }, errors: [] });
});

test('a run: metrics of exploration and coverage runs', () => {
  const base = { id: 'r1', kind: 'exploration', robot: 'arm6', scene: 'E1', algorithm: 'rf', params: { K: 20 },
                 budget: { time_max: 20 }, seed: 3, label: '', status: 'succeeded', progress: 1, stop_reason: 'time_budget',
                 error: null, created_at: '2026-01-01T00:00:00Z', started_at: null, finished_at: null, links: {} };
  const r = shapes.run({ ...base, metrics: { explored_m3: 0.4, unknown_m3: 2, energy: 31, time_s: 19.5, steps: 4 } });
  assert.deepEqual([r.id, r.status, r.stopReason, r.seed, r.progress], ['r1', 'succeeded', 'time_budget', 3, 1]);
  assert.deepEqual(r.metrics, { t: 19.5, step: 4, energy: 31, explored: 0.4, unknown: 2, predictedGain: null, obtainedGain: null });
  const c = shapes.run({ ...base, kind: 'coverage', metrics: { covered_m3: 0.2, energy: 5, time_s: 3 } });
  assert.equal(c.metrics.explored, 0.2);
  assert.equal(shapes.run({ ...base, metrics: {} }).metrics.energy, null);
});

test('an experiment and its results', () => {
  const e = shapes.experiment({ id: 'x1', label: 'tiny', status: 'running', error: null, created_at: 'c', started_at: 's',
    finished_at: null, links: {}, progress: { done: 1, total: 4 },
    definition: { algorithms: ['rf'], scenes: ['E1'], seeds: [1, 2], budgets: [0, 0.5], energy_unit: 320, params: {} } });
  assert.deepEqual([e.id, e.status, e.done, e.total, e.definition.energyUnit], ['x1', 'running', 1, 4, 320]);
  assert.deepEqual(e.definition.seeds, [1, 2]);
  const r = shapes.experimentResults({ definition: {}, reference_volume: { E1: 0.5 },
    curves: [{ algorithm: 'rf', scene: 'E1', stop_reasons: { time_budget: 2 },
               points: [{ budget: 0, energy: 0, mean: 0.1, std: 0, ci95: null, n: 2 }] }],
    runs: [{ algorithm: 'rf', scene: 'E1', seed: 1, stop_reason: 'energy_budget', steps: 3, energy: 40, time_s: 6, explored: 0.3 }],
    figures: [{ name: 'fig', reproduces: 'Fig. 5.8', scene: 'E1', algorithms: ['rf'], max_budget: 0.5, files: [] }] });
  assert.deepEqual(r.curves[0].points[0], { budget: 0, energy: 0, mean: 0.1, std: 0, ci95: null, n: 2 });
  assert.deepEqual(r.runs[0], { algorithm: 'rf', scene: 'E1', seed: 1, stopReason: 'energy_budget', steps: 3, energy: 40,
                                time: 6, explored: 0.3 });
  assert.equal(r.figures[0].name, 'fig');
  assert.equal(r.referenceVolume.E1, 0.5);
});

test('stop reasons are explained in words, unknown ones left alone', () => {
  assert.match(shapes.stopReasonText('time_budget'), /T_max/);
  assert.match(shapes.stopReasonText('energy_budget'), /J_max/);
  assert.equal(shapes.stopReasonText('something_new'), '');
});

test('plan results read the keys of tauex plan --json', () => {
  const r = shapes.planResult({ found: true, status: 'solved', path: [[0, 0], [1, 1]], ista: 31.7, ed: 1.27, energy: 29.9,
                                admissible: true, duration_s: 1.59, planning_time_s: 0.41, tree_size: 371, iterations: 500 });
  assert.deepEqual(r, { found: true, status: 'solved', path: [[0, 0], [1, 1]], ista: 31.7, ed: 1.27, energy: 29.9,
                        admissible: true, duration: 1.59, planningTime: 0.41, treeSize: 371, iterations: 500 });
  const none = shapes.planResult({ found: false, status: 'no_path', path: [], ista: null, ed: null, energy: null });
  assert.equal(none.found, false);
  assert.equal(none.status, 'no_path');
  assert.equal(none.energy, null);
  assert.deepEqual(shapes.planRequest({ robot: 'arm6', scene: 'E1', start: [0], goal: [1], cost: 'ed', iterations: 300, seed: 2 }),
                   { robot: 'arm6', scene: 'E1', start: [0], goal: [1], planner: 'rrt_star', cost: 'ed', iterations: 300, seed: 2 });
});

test('budget: positive numbers or empty', () => {
  assert.deepEqual(params.readBudget('50', ''), { budget: { energy_max: 50 }, errors: [] });
  assert.deepEqual(params.readBudget('-1', 'x').errors.map((e) => e.path), ['budget.energy_max', 'budget.time_max']);
});

test('stream text frames are normalised', () => {
  const hello = shapes.streamEvent(JSON.stringify({ type: 'hello', protocol: 1, seq: 0, run_id: 'r1', robot: 'arm6',
                                                    scene: 'E1', map: { resolution_m: 0.04, min: [0, 0, 0], max: [1, 1, 1] } }));
  assert.equal(hello.runId, 'r1');
  assert.equal(hello.resolution, 0.04);
  const m = shapes.streamEvent(JSON.stringify({ type: 'metrics', seq: 4, step: 1, t: 2, energy: 3.5 }));
  assert.equal(m.metrics.energy, 3.5);
  assert.equal(m.metrics.explored, null);
  assert.equal(shapes.streamEvent('{"type":"finished","seq":9,"reason":"energy_budget","steps":2,"t":1,"energy":3,' +
                                  '"volumes":{"explored_m3":1,"unknown_m3":2,"free_m3":1,"occupied_m3":0}}').reason, 'energy_budget');
  assert.equal(shapes.streamEvent('not json').type, 'invalid');
  assert.equal(shapes.streamEvent('{"type":"something"}').type, 'unknown');
});

test('a stored trace as columns', () => {
  const cols = shapes.trace({ run_id: 'r', samples: [{ step: 0, t: 0, energy: 0, explored_m3: 0, unknown_m3: 3 },
                                                     { step: 1, t: 1, energy: 2, explored_m3: 0.1, unknown_m3: 2.9 }] });
  assert.deepEqual(cols.energy, [0, 2]);
  assert.deepEqual(cols.explored, [0, 0.1]);
  assert.deepEqual(cols.step, [0, 1]);
  assert.deepEqual(shapes.trajectory({ run_id: 'r', samples: [{ t: 0.5, q: [1, 2] }] }), [{ t: 0.5, q: [1, 2] }]);
});

test('mesh triangles from the scene response', () => {
  const tris = shapes.meshTriangles({ type: 'mesh', file: 'x.off', mesh: { vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0]], triangles: [[0, 1, 2]] } });
  assert.deepEqual(tris, [0, 0, 0, 1, 0, 0, 0, 1, 0]);
  assert.deepEqual(shapes.meshTriangles({ type: 'mesh', file: 'x.off' }), []);
});

test('reconnect backoff doubles from 0.5 s and stops at 10 s', async () => {
  const { backoffDelay } = await import('../src/stream_client.js');
  assert.deepEqual([0, 1, 2, 3, 4, 5, 9].map((n) => backoffDelay(n)), [500, 1000, 2000, 4000, 8000, 10000, 10000]);
});

test('server frames: volumes under `volumes` with _m3, gains with _m3, hello resolution_m', () => {
  const scan = shapes.streamEvent(JSON.stringify({ type: 'metrics', seq: 9, step: 2, t: 1.5,
    volumes: { unknown_m3: 10, free_m3: 1, occupied_m3: 0.2, explored_m3: 1.2 },
    predicted_gain_m3: 0.3, obtained_gain_m3: 0.25 }));
  assert.equal(scan.metrics.explored, 1.2);
  assert.equal(scan.metrics.unknown, 10);
  assert.equal(scan.metrics.energy, null);
  assert.equal(scan.metrics.predictedGain, 0.3);
  const hello = shapes.streamEvent('{"type":"hello","seq":0,"run_id":"r","map":{"resolution_m":0.04,"min":[0,0,0],"max":[1,1,1]}}');
  assert.equal(hello.resolution, 0.04);
  assert.deepEqual(hello.bounds, { min: [0, 0, 0], max: [1, 1, 1] });
  const robot = shapes.streamEvent('{"type":"robot","seq":3,"t":[0.1,0.2],"q":[[1,2],[3,4]]}');
  assert.deepEqual(robot.samples, [{ t: 0.1, q: [1, 2] }, { t: 0.2, q: [3, 4] }]);
  const snap = shapes.streamEvent(JSON.stringify({ type: 'snapshot', seq: 5, status: 'succeeded',
    robot: { t: 3, q: [0, 1] }, metrics: { energy: 4, volumes: { explored_m3: 0.5 } },
    finished: { reason: 'energy_budget', message: '' } }));
  assert.equal(snap.status, 'succeeded');
  assert.deepEqual(snap.samples, [{ t: 3, q: [0, 1] }]);
  assert.equal(snap.metrics.energy, 4);
  assert.equal(snap.metrics.explored, 0.5);
  assert.equal(snap.finished.reason, 'energy_budget');
  const fin = shapes.streamEvent('{"type":"finished","reason":"time_budget","energy":7,"volumes":{"explored_m3":0.9}}');
  assert.equal(fin.metrics.energy, 7);
  assert.equal(fin.metrics.explored, 0.9);
});

test('the voxel list of the server', () => {
  const m = shapes.voxelList({ run_id: 'r', resolution_m: 0.04, min: [0, 0, 0], max: [1, 1, 1], voxels: [[1, 2, 3, 2], [4, 5, 6, 1]] });
  assert.equal(m.resolution, 0.04);
  assert.deepEqual([...m.frame.keys], [1, 2, 3, 4, 5, 6]);
  assert.deepEqual([...m.frame.states], [2, 1]);
});

test('the terminal run states are run statuses of the contract', () => {
  const statuses = schemaAt('#/components/schemas/RunStatus').enum;
  for (const s of shapes.kTerminal) assert.ok(statuses.includes(s), `${s} is no RunStatus (${statuses.join(', ')})`);
  assert.deepEqual([...shapes.kTerminal].sort(), statuses.filter((s) => s !== 'queued' && s !== 'running').sort());
});
