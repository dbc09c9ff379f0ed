import { test } from 'node:test';
import assert from 'node:assert/strict';

import { InstanceSlots, VoxelIndex } from '../src/voxel_index.js';
import { VoxelState, packKey } from '../src/stream_decoder.js';
import { Rng } from './rng.js';

function checkInvariants(slots) {
  assert.equal(slots.slotOf.size, slots.keys.length);
  slots.keys.forEach((k, i) => assert.equal(slots.slotOf.get(k), i));
}

test('swap-remove keeps slots dense and the inverse map exact', () => {
  const s = new InstanceSlots();
  for (const k of [10, 11, 12, 13]) s.add(k);
  assert.deepEqual(s.takeDirty(), { lo: 0, hi: 3, slots: [0, 1, 2, 3] });
  assert.ok(s.remove(11));
  assert.deepEqual(s.keys, [10, 13, 12]);
  assert.deepEqual(s.takeDirty(), { lo: 1, hi: 1, slots: [1] });
  assert.ok(!s.remove(11));
  assert.ok(s.remove(12));  // the last one: no move, nothing to upload
  const d = s.takeDirty();
  assert.ok(d.lo > d.hi);
  assert.deepEqual(d.slots, []);
  assert.equal(s.add(10), 0);  // already present
  checkInvariants(s);
});

test('random adds and removes agree with a Set model', () => {
  const rng = new Rng(42);
  const s = new InstanceSlots();
  const model = new Set();
  for (let i = 0; i < 5000; ++i) {
    const k = rng.int(200);
    if (rng.next() < 0.6) {
      s.add(k);
      model.add(k);
    } else {
      assert.equal(s.remove(k), model.delete(k));
    }
  }
  assert.deepEqual([...s.keys].sort((a, b) => a - b), [...model].sort((a, b) => a - b));
  checkInvariants(s);
});

test('VoxelIndex moves a voxel between state layers and counts changes', () => {
  const v = new VoxelIndex();
  const a = packKey(1, 2, 3), b = packKey(4, 5, 6);
  assert.equal(v.apply([a, b], [VoxelState.kFree, VoxelState.kOccupied]), 2);
  assert.equal(v.count(VoxelState.kFree), 1);
  assert.equal(v.count(VoxelState.kOccupied), 1);
  assert.equal(v.apply([a], [VoxelState.kOccupied]), 1);  // free → occupied
  assert.equal(v.count(VoxelState.kFree), 0);
  assert.equal(v.count(VoxelState.kOccupied), 2);
  assert.equal(v.apply([a], [VoxelState.kOccupied]), 0);  // no change
  assert.equal(v.apply([b, packKey(9, 9, 9)], [VoxelState.kUnknown, VoxelState.kUnknown]), 2);
  assert.equal(v.count(VoxelState.kOccupied), 1);
  assert.equal(v.count(VoxelState.kUnknown), 2);
  assert.equal(v.stateOf.size, 3);
  v.clear();
  assert.equal(v.count(VoxelState.kOccupied), 0);
});

test('VoxelIndex after random change sets matches the last state written per key', () => {
  const rng = new Rng(7);
  const v = new VoxelIndex();
  const truth = new Map();
  for (let batch = 0; batch < 50; ++batch) {
    const keys = [], states = [];
    for (let i = 0; i < 100; ++i) {
      const k = packKey(rng.int(8), rng.int(8), rng.int(8));
      const s = rng.int(3);
      keys.push(k);
      states.push(s);
      truth.set(k, s);
    }
    v.apply(keys, states);
  }
  assert.deepEqual(new Map([...v.stateOf].sort()), new Map([...truth].sort()));
  for (const [s, layer] of v.layers) {
    checkInvariants(layer);
    assert.equal(layer.size, [...truth.values()].filter((x) => x === s).length);
  }
});
