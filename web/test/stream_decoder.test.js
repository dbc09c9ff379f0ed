import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

import { decodeVoxelFrame, StreamDecodeError, packKey, unpackKey, keyToCoord, FrameKind }
  from '../src/stream_decoder.js';

const fixtures = join(dirname(fileURLToPath(import.meta.url)), '../../tests/data/stream');
const expected = JSON.parse(readFileSync(join(fixtures, 'expected.json'), 'utf8'));
const bytesOf = (file) => readFileSync(join(fixtures, file));

test('fixtures list valid and invalid frames', () => {
  assert.ok(expected.valid.length >= 3);
  assert.ok(expected.invalid.length >= 4);
});

for (const f of expected.valid) {
  test(`decodes ${f.file}`, () => {
    const data = bytesOf(f.file);
    assert.equal(data.byteLength, f.bytes);
    assert.equal(data.byteLength, 9 + 7 * f.voxels.length);
    const d = decodeVoxelFrame(data);
    assert.equal(d.kind, f.kind);
    assert.equal(d.seq, f.seq);
    assert.equal(d.count, f.voxels.length);
    const got = [];
    for (let i = 0; i < d.count; ++i) {
      got.push([d.keys[3 * i], d.keys[3 * i + 1], d.keys[3 * i + 2], d.states[i]]);
    }
    assert.deepEqual(got, f.voxels);
  });
}

for (const f of expected.invalid) {
  test(`rejects ${f.file} with ${f.reason}`, () => {
    assert.throws(() => decodeVoxelFrame(bytesOf(f.file)),
                  (e) => e instanceof StreamDecodeError && e.reason === f.reason);
  });
}

test('decodes from an ArrayBuffer and from a view at a non-zero offset', () => {
  const data = bytesOf('changes_small.bin');
  const padded = new Uint8Array(data.byteLength + 3);
  padded.set(data, 3);
  const fromView = decodeVoxelFrame(new Uint8Array(padded.buffer, 3, data.byteLength));
  const fromBuffer = decodeVoxelFrame(padded.slice(3).buffer);
  assert.deepEqual(fromView, fromBuffer);
  assert.equal(fromView.kind, FrameKind.kChanges);
});

test('rejects text where bytes are expected', () => {
  assert.throws(() => decodeVoxelFrame('hello'), (e) => e.reason === 'not_binary');
});

test('packKey is a bijection over the key range', () => {
  for (const k of [[0, 0, 0], [65535, 65535, 65535], [1, 2, 3], [32768, 0, 65535]]) {
    const p = packKey(...k);
    assert.ok(Number.isSafeInteger(p));
    assert.deepEqual(unpackKey(p), k);
  }
  assert.notEqual(packKey(1, 0, 0), packKey(0, 1, 0));
});

test('keyToCoord matches OctoMap (centre of the voxel, key 32768 at +res/2)', () => {
  assert.equal(keyToCoord(32768, 0.1), 0.05);
  assert.ok(Math.abs(keyToCoord(32767, 0.04) + 0.02) < 1e-12);
  assert.ok(Math.abs(keyToCoord(32768 + 30, 0.04) - 1.22) < 1e-12);
});
