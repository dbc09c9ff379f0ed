import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

import { Kinematics, rpyMatrix, axisAngle, multiply, translation, rotateVector, originPose }
  from '../src/kinematics.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '../..');
const load = (p) => JSON.parse(readFileSync(join(root, p), 'utf8'));
const arm6 = new Kinematics(load('scenes/robots/arm6.json'));

function near(a, b, tol = 1e-12) {
  assert.equal(a.length, b.length);
  a.forEach((v, i) => assert.ok(Math.abs(v - b[i]) <= tol, `component ${i}: ${v} vs ${b[i]} (${a} vs ${b})`));
}

test('arm6 has 6 planning joints with the JSON limits', () => {
  assert.equal(arm6.dof(), 6);
  near(arm6.limits()[3], [0.0, 2.5]);
});

test('arm6 tool hangs at (0, 0, -0.70) at q = 0', () => {
  near(translation(arm6.toolPose([0, 0, 0, 0, 0, 0])), [0, 0, -0.7]);
});

test('arm6 tool is at (0.40, 0, -0.30) with the elbow bent by pi/2', () => {
  near(translation(arm6.toolPose([0, 0, 0, Math.PI / 2, 0, 0])), [0.4, 0, -0.3]);
});

test('arm6 shoulder flexion by pi/2 swings the straight arm forward to +x', () => {
  near(translation(arm6.toolPose([0, Math.PI / 2, 0, 0, 0, 0])), [0.7, 0, 0]);
});

test('arm6 sensor looks straight down at q = 0 (its +z is -z of the base)', () => {
  const X = arm6.sensorPose([0, 0, 0, 0, 0, 0]);
  near(translation(X), [0.05, 0, -0.69]);
  near(rotateVector(X, [0, 0, 1]), [0, 0, -1]);
});

test('the base pose moves the tool rigidly', () => {
  const base = originPose({ xyz: [0, 0, 1.2] });
  near(translation(arm6.toolPose([0, 0, 0, 0, 0, 0], base)), [0, 0, 0.5]);
});

test('capsules follow their links (upper arm from -0.02 to -0.27 at q = 0)', () => {
  const caps = arm6.capsules([0, 0, 0, 0, 0, 0]);
  const upper = caps.find((c) => c.link === 'upper_arm');
  near(upper.from, [0, 0, -0.02]);
  near(upper.to, [0, 0, -0.27]);
  assert.equal(upper.radius, 0.05);
  assert.equal(caps.length, 5);
});

test('planar 2R closed form: tool at -(l1 sin q1 + l2 sin(q1+q2), 0, l1 cos q1 + l2 cos(q1+q2))', () => {
  const k = new Kinematics(load('api/examples/valid/robot_planar2.json'));
  assert.equal(k.dof(), 2);
  for (const [q1, q2] of [[0, 0], [0.3, -0.7], [1.1, 0.4], [-2.0, 1.5]]) {
    const x = -(1.0 * Math.sin(q1) + 0.8 * Math.sin(q1 + q2));
    const z = -(1.0 * Math.cos(q1) + 0.8 * Math.cos(q1 + q2));
    near(translation(k.toolPose([q1, q2])), [x, 0, z], 1e-12);
  }
});

test('pendulum: tool on a circle of the pendulum length', () => {
  const robot = load('api/examples/valid/robot_pendulum.json');
  const k = new Kinematics(robot);
  const r0 = Math.hypot(...translation(k.toolPose(new Array(k.dof()).fill(0))));
  for (const a of [0.2, 1.0, -2.5]) {
    const q = new Array(k.dof()).fill(0);
    q[0] = a;
    assert.ok(Math.abs(Math.hypot(...translation(k.toolPose(q))) - r0) < 1e-12);
  }
});

test('rpy is Rz(yaw)·Ry(pitch)·Rx(roll)', () => {
  const [r, p, y] = [0.3, -0.5, 1.2];
  const R = rpyMatrix([r, p, y]);
  const X = multiply(multiply(axisAngle([0, 0, 1], y), axisAngle([0, 1, 0], p)), axisAngle([1, 0, 0], r));
  near(R, [X[0], X[1], X[2], X[4], X[5], X[6], X[8], X[9], X[10]]);
});

test('wrong configuration size and unknown parent are errors', () => {
  assert.throws(() => arm6.toolPose([0, 0]), /configuration has 2 values/);
  assert.throws(() => new Kinematics({ joints: [{ name: 'j', parent: 'nowhere', axis: [0, 0, 1], link: { name: 'l' } }] }),
                /unknown parent link "nowhere"/);
});

// The engine's poses of every built-in robot (tests/data/kinematics/poses.json, written and
// checked by the engine's KinematicsFixture test): the robot as GET /robots/{id} sends it, and
// its sensor and tool poses and capsules at five configurations.
const enginePoses = load('tests/data/kinematics/poses.json');

for (const [id, entry] of Object.entries(enginePoses)) {
  test(`${id}: sensor, tool and capsules match the engine at ${entry.configurations.length} configurations`, () => {
    const k = new Kinematics(entry.robot);
    for (const c of entry.configurations) {
      near(k.sensorPose(c.q), c.sensor, 1e-9);
      near(k.toolPose(c.q), c.tool, 1e-9);
      const capsules = k.capsules(c.q);
      assert.equal(capsules.length, c.capsules.length, `${id}: capsule count`);
      capsules.forEach((got, i) => {
        near(got.from, c.capsules[i].from, 1e-9);
        near(got.to, c.capsules[i].to, 1e-9);
        assert.ok(Math.abs(got.radius - c.capsules[i].radius) <= 1e-12);
      });
    }
  });
}
