import { test } from 'node:test';
import assert from 'node:assert/strict';

import * as shapes from '../src/shapes.js';
import * as params from '../src/params.js';

test('lists come bare or in an envelope', () => {
  assert.deepEqual(shapes.listItems([1, 2], 'robots'), [1, 2]);
  assert.deepEqual(shapes.listItems({ robots: [3] }, 'robots'), [3]);
  assert.deepEqual(shapes.listItems({ items: [4] }, 'robots'), [4]);
  assert.deepEqual(shapes.listItems(null, 'robots'), []);
});

test('error paths become dotted field names', () => {
  assert.equal(shapes.fieldPath('/params/K'), 'params.K');
  assert.equal(shapes.fieldPath('#/budget/energy_max'), 'budget.energy_max');
  assert.equal(shapes.fieldPath('params.K'), 'params.K');
  assert.equal(shapes.fieldPath('start[3]'), 'start.3');
  const p = shapes.problem({ title: 'Invalid parameter', code: 'invalid_parameter',
                             errors: [{ path: '/params/K', message: 'must be ≤ 10000' }] }, 422);
  assert.equal(p.status, 422);
  assert.deepEqual(p.errors, [{ path: 'params.K', message: 'must be ≤ 10000' }]);
});

test('algorithm parameters keep type, default, range, doc and unit', () => {
  const a = shapes.algorithm({ name: 'exp_tau_rrt_star', params: [
    { name: 'K', type: 'integer', default: 500, min: 10, max: 10000, doc: 'iterations' },
    { name: 'lambda', type: 'double', default: 0.5, range: [0, 1], unit: '1/J' },
    { name: 'reuse', type: 'boolean', default: true },
  ] });
  assert.deepEqual(a.params.map((p) => p.type), ['int', 'double', 'bool']);
  assert.equal(a.params[1].min, 0);
  assert.equal(a.params[1].max, 1);
  assert.equal(a.params[1].unit, '1/J');
  assert.deepEqual(params.defaults(a), { K: 500, lambda: 0.5, reuse: true });
  const bad = params.read(a, { K: '2.5', lambda: '3', reuse: false });
  assert.deepEqual(bad.errors.map((e) => e.path), ['params.K', 'params.lambda']);
  const ok = params.read(a, { K: '200', lambda: '0.25', reuse: false });
  assert.deepEqual(ok, { values: { K: 200, lambda: 0.25, reuse: false }, errors: [] });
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
  const hello = shapes.streamEvent(JSON.stringify({ type: 'hello', seq: 0, run_id: 'r1', robot: 'arm6',
                                                    scene: 'E1', map: { resolution: 0.04 } }));
  assert.equal(hello.runId, 'r1');
  assert.equal(hello.resolution, 0.04);
  const robot = shapes.streamEvent(JSON.stringify({ type: 'robot', seq: 3, samples: [{ t: 0.1, q: [1, 2] }] }));
  assert.deepEqual(robot.samples, [{ t: 0.1, q: [1, 2] }]);
  const m = shapes.streamEvent(JSON.stringify({ type: 'metrics', seq: 4, t: 2, energy: 3.5,
                                                explored_volume: 0.2, predicted_gain: 0.1, obtained_gain: 0.08 }));
  assert.equal(m.metrics.energy, 3.5);
  assert.equal(m.metrics.explored, 0.2);
  assert.equal(m.metrics.obtainedGain, 0.08);
  assert.equal(shapes.streamEvent('{"type":"finished","reason":"energy_budget"}').reason, 'energy_budget');
  assert.equal(shapes.streamEvent('not json').type, 'invalid');
  assert.equal(shapes.streamEvent('{"type":"something"}').type, 'unknown');
});

test('traces come as rows or as columns', () => {
  const rows = shapes.trace([{ t: 0, energy: 0, explored_volume: 0 }, { t: 1, energy: 2, explored_volume: 0.1 }]);
  const cols = shapes.trace({ t: [0, 1], energy: [0, 2], explored_volume: [0, 0.1] });
  assert.deepEqual(rows.energy, [0, 2]);
  assert.deepEqual(cols.explored, rows.explored);
});

test('mesh triangles: indexed or as corner lists', () => {
  const indexed = shapes.meshTriangles({ vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0]], triangles: [[0, 1, 2]] });
  const corners = shapes.meshTriangles({ triangles: [[[0, 0, 0], [1, 0, 0], [0, 1, 0]]] });
  assert.deepEqual(indexed, [0, 0, 0, 1, 0, 0, 0, 1, 0]);
  assert.deepEqual(corners, indexed);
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

test('stored trace and voxel list shapes of the server', () => {
  const tr = shapes.trace({ run_id: 'r', samples: [{ step: 0, t: 0, energy: 0, explored_m3: 0, unknown_m3: 5 },
                                                    { step: 1, t: 2, energy: 3, explored_m3: 0.4, unknown_m3: 4.6 }] });
  assert.deepEqual(tr.explored, [0, 0.4]);
  assert.deepEqual(tr.unknown, [5, 4.6]);
  const m = shapes.voxelList({ resolution_m: 0.04, voxels: [[1, 2, 3, 2], [4, 5, 6, 1]] });
  assert.equal(m.resolution, 0.04);
  assert.deepEqual([...m.frame.keys], [1, 2, 3, 4, 5, 6]);
  assert.deepEqual([...m.frame.states], [2, 1]);
  const a = shapes.algorithm({ name: 'rf', kind: 'exploration', summary: 'random frontier', params: [] });
  assert.equal(a.doc, 'random frontier');
});
