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
