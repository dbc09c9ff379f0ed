import { test } from 'node:test';
import assert from 'node:assert/strict';

import { Playback } from '../src/playback.js';

const near = (a, b) => a.forEach((v, i) => assert.ok(Math.abs(v - b[i]) < 1e-12, `${a} vs ${b}`));

test('nothing to show before the first sample', () => {
  assert.equal(new Playback().at(10), null);
});

test('live: follows up to 2 s behind the newest sample and interpolates linearly', () => {
  const p = new Playback();
  p.push([{ t: 0, q: [0, 0] }, { t: 1, q: [1, 2] }, { t: 3, q: [3, 6] }]);
  near(p.at(100), [1, 2]);      // starts 2 s behind t = 3
  near(p.at(100.5), [1.5, 3]);  // half-way between t = 1 and t = 3
  near(p.at(102), [3, 6]);      // reached the newest sample
  near(p.at(102.3), [3, 6]);    // and holds it
});

test('replay: starts from the first sample', () => {
  const p = new Playback();
  p.replay = true;
  p.push([{ t: 5, q: [0] }, { t: 6, q: [1] }]);
  near(p.at(50), [0]);
  near(p.at(50.25), [0.25]);
  near(p.at(51), [1]);
});

test('a sample older than the last starts a new sequence', () => {
  const p = new Playback();
  p.push([{ t: 4, q: [4] }]);
  p.push([{ t: 0, q: [9] }]);
  assert.equal(p.samples.length, 1);
  near(p.at(1), [9]);
});
