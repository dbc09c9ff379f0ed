// Forward kinematics of a tauex robot JSON (scenes/robots/*.json), in the robot's own z-up
// frames. Poses are 4×4 row-major homogeneous transforms stored as flat arrays of 16 numbers.
//
// The model: joints are listed parents first; a joint's "parent" names its parent link
// ("base" for the root), by default the previous joint's link. X_PL(q) = X_PJ · Rot(axis, q),
// with X_PJ from the joint's origin {xyz, rpy} and R = Rz(yaw)·Ry(pitch)·Rx(roll). Joints with
// "fixed": true sit at "fixed_position"; the others are the planning joints, in order.

/** The identity pose. */
export function identity() {
  return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
}

/** a·b for 4×4 row-major poses. */
export function multiply(a, b) {
  const out = new Array(16);
  for (let r = 0; r < 4; ++r) {
    for (let c = 0; c < 4; ++c) {
      let s = 0;
      for (let k = 0; k < 4; ++k) s += a[r * 4 + k] * b[k * 4 + c];
      out[r * 4 + c] = s;
    }
  }
  return out;
}

/** Applies pose X to the point p = [x, y, z] [m]. */
export function transformPoint(X, p) {
  return [
    X[0] * p[0] + X[1] * p[1] + X[2] * p[2] + X[3],
    X[4] * p[0] + X[5] * p[1] + X[6] * p[2] + X[7],
    X[8] * p[0] + X[9] * p[1] + X[10] * p[2] + X[11],
  ];
}

/** Rotates the direction d = [x, y, z] by the rotation part of X. */
export function rotateVector(X, d) {
  return [
    X[0] * d[0] + X[1] * d[1] + X[2] * d[2],
    X[4] * d[0] + X[5] * d[1] + X[6] * d[2],
    X[8] * d[0] + X[9] * d[1] + X[10] * d[2],
  ];
}

/** Translation part [m] of the pose X. */
export function translation(X) {
  return [X[3], X[7], X[11]];
}

function fromRotation(R, t) {
  return [R[0], R[1], R[2], t[0], R[3], R[4], R[5], t[1], R[6], R[7], R[8], t[2], 0, 0, 0, 1];
}

/** Rotation matrix (row-major 3×3) of roll-pitch-yaw [rad]: Rz(yaw)·Ry(pitch)·Rx(roll). */
export function rpyMatrix(rpy) {
  const [r, p, y] = rpy;
  const cr = Math.cos(r), sr = Math.sin(r);
  const cp = Math.cos(p), sp = Math.sin(p);
  const cy = Math.cos(y), sy = Math.sin(y);
  return [
    cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
    sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
    -sp, cp * sr, cp * cr,
  ];
}

/** Pose of a JSON origin {xyz?, rpy?} (both default to zero). */
export function originPose(origin) {
  const xyz = (origin && origin.xyz) || [0, 0, 0];
  const rpy = (origin && origin.rpy) || [0, 0, 0];
  return fromRotation(rpyMatrix(rpy), xyz);
}

/** Rotation by angle q [rad] about the axis a (normalised here), as a pose. */
export function axisAngle(a, q) {
  const n = Math.hypot(a[0], a[1], a[2]);
  if (!(n > 0)) throw new Error('joint axis must be non-zero');
  const x = a[0] / n, y = a[1] / n, z = a[2] / n;
  const c = Math.cos(q), s = Math.sin(q), v = 1 - c;
  return fromRotation(
    [
      x * x * v + c, x * y * v - z * s, x * z * v + y * s,
      y * x * v + z * s, y * y * v + c, y * z * v - x * s,
      z * x * v - y * s, z * y * v + x * s, z * z * v + c,
    ],
    [0, 0, 0]);
}

/**
 * A robot prepared for repeated FK: the joint order, each joint's parent link and which
 * joints plan. Throws on an unknown parent link.
 */
export class Kinematics {
  constructor(robot) {
    this.robot = robot;
    this.joints = [];
    const known = new Set(['base']);
    let previous = 'base';
    for (const j of robot.joints || []) {
      const parent = j.parent || previous;
      if (!known.has(parent)) throw new Error(`joint ${j.name}: unknown parent link "${parent}"`);
      this.joints.push({
        name: j.name,
        parent,
        link: j.link.name,
        X_PJ: originPose(j.origin),
        axis: j.axis || [0, 0, 1],
        fixed: Boolean(j.fixed),
        fixedPosition: j.fixed_position || 0,
        limits: (j.limits && j.limits.position) || [-Math.PI, Math.PI],
        collision: j.link.collision || [],
      });
      known.add(j.link.name);
      previous = j.link.name;
    }
    this.planning = this.joints.filter((j) => !j.fixed);
  }

  /** Number of planning joints. */
  dof() {
    return this.planning.length;
  }

  /** Position limits [rad] of the planning joints, [[lo, hi], ...]. */
  limits() {
    return this.planning.map((j) => j.limits.slice());
  }

  /**
   * Pose of every link in the base frame for planning joint values q [rad] (length dof()).
   * Returns a Map link name → pose; "base" maps to X_base (identity unless given).
   */
  linkPoses(q, X_base = identity()) {
    if (!q || q.length !== this.dof()) {
      throw new Error(`configuration has ${q ? q.length : 0} values, the robot ${this.dof()}`);
    }
    const poses = new Map([['base', X_base]]);
    let i = 0;
    for (const j of this.joints) {
      const angle = j.fixed ? j.fixedPosition : q[i++];
      poses.set(j.link, multiply(multiply(poses.get(j.parent), j.X_PJ), axisAngle(j.axis, angle)));
    }
    return poses;
  }

  /** Pose of a frame {link, origin} (the tool or the sensor) for q. */
  framePose(frame, q, X_base = identity()) {
    const poses = this.linkPoses(q, X_base);
    const X_L = poses.get(frame.link);
    if (!X_L) throw new Error(`unknown link "${frame.link}"`);
    return multiply(X_L, originPose(frame.origin));
  }

  /** Tool centre point pose X_BT(q) (or in the world when X_base is the base pose). */
  toolPose(q, X_base = identity()) {
    return this.framePose(this.robot.tool, q, X_base);
  }

  /** Sensor frame pose X_BS(q); the sensor looks along its +z. */
  sensorPose(q, X_base = identity()) {
    return this.framePose(this.robot.sensor, q, X_base);
  }

  /**
   * World capsules for q: [{link, from, to, radius}] with end centres [m] in the frame of
   * X_base. Spheres come out as capsules of zero length.
   */
  capsules(q, X_base = identity()) {
    const poses = this.linkPoses(q, X_base);
    const out = [];
    for (const j of this.joints) {
      const X = poses.get(j.link);
      for (const c of j.collision) {
        if (c.type === 'capsule') {
          out.push({ link: j.link, from: transformPoint(X, c.from), to: transformPoint(X, c.to),
                     radius: c.radius });
        } else if (c.type === 'sphere') {
          const p = transformPoint(X, c.center || [0, 0, 0]);
          out.push({ link: j.link, from: p, to: p, radius: c.radius });
        }
      }
    }
    return out;
  }
}
