// The 3-D view: a three.js renderer with orbit/pan/zoom, the scene's obstacles, workspace box
// and safe region, robot arms posed by our FK, voxel layers, paths and the sensor frustum.
//
// Every coordinate given to this module is in the world frame of tauex (z up, metres). The one
// and only conversion to three.js's y-up convention is the rotation of `this.world` below;
// everything is added under that group.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

import { originPose, translation, transformPoint } from './kinematics.js';
import { meshTriangles, safeRegion } from './shapes.js';

/** THREE.Matrix4 of a row-major 4×4 pose (flat array of 16). */
export function toMatrix4(X) {
  const m = new THREE.Matrix4();
  m.set(...X);
  return m;
}

const kObstacleColor = 0x8d99a6;

function obstacleGeometry(o) {
  switch (o.type) {
    case 'box':
      return new THREE.BoxGeometry(o.size[0], o.size[1], o.size[2]);
    case 'sphere':
      return new THREE.SphereGeometry(o.radius, 32, 16);
    case 'cylinder':
      return new THREE.CylinderGeometry(o.radius, o.radius, o.length, 32).rotateX(Math.PI / 2);
    case 'capsule':
      return new THREE.CapsuleGeometry(o.radius, o.length, 8, 24).rotateX(Math.PI / 2);
    case 'mesh': {
      const tris = meshTriangles(o);
      if (tris.length === 0) return null;
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(tris, 3));
      g.computeVertexNormals();
      return g;
    }
    default:
      return null;
  }
}

export class Viewer {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(0xe9edf2);
    container.prepend(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.world = new THREE.Group();
    this.world.rotation.x = -Math.PI / 2;  // tauex z-up → three.js y-up, here and nowhere else
    this.scene.add(this.world);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(2, 5, 3);
    this.scene.add(sun);

    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = true;
    this.lookAt([2.6, -2.4, 2.4], [0, 0, 1.0]);

    this.sceneGroup = new THREE.Group();
    this.world.add(this.sceneGroup);
    this.frameHooks = new Set();

    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
    // Renders on demand: when invalidate() was called, a frame hook reported a change (any
    // return value but false), the camera moved, or at least once a second as a safety net.
    // Software WebGL (no GPU) then costs nothing while the picture stands still.
    this.dirty = true;
    this.lastRender = -Infinity;
    this.frames = 0;
    const loop = (now) => {
      for (const hook of this.frameHooks) if (hook(now) !== false) this.dirty = true;
      if (this.controls.update()) this.dirty = true;
      if (this.dirty || now - this.lastRender > 1000) {
        this.dirty = false;
        this.lastRender = now;
        ++this.frames;
        this.renderer.render(this.scene, this.camera);
      }
      this.raf = requestAnimationFrame(loop);
    };
    this.raf = requestAnimationFrame(loop);
  }

  /** Asks for a new frame (after changing anything drawn outside add/remove/showScene). */
  invalidate() {
    this.dirty = true;
  }

  /** World point → three.js coordinates (through the world group). */
  toThree(p) {
    this.world.updateMatrixWorld();
    return this.world.localToWorld(new THREE.Vector3(p[0], p[1], p[2]));
  }

  /** Places the camera at eye looking at target, both world points [m]. */
  lookAt(eye, target) {
    this.camera.position.copy(this.toThree(eye));
    this.controls.target.copy(this.toThree(target));
    this.controls.update();
    this.invalidate();
  }

  resize() {
    const w = this.container.clientWidth || 1, h = this.container.clientHeight || 1;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.invalidate();
  }

  /** Adds a callback run before each frame with the rAF time [ms]; returns its remover. */
  onFrame(hook) {
    this.frameHooks.add(hook);
    return () => this.frameHooks.delete(hook);
  }

  /** Adds an object to the world (z-up) group. */
  add(object) {
    this.world.add(object);
    this.invalidate();
    return object;
  }

  remove(object) {
    if (!object) return;
    this.world.remove(object);
    this.invalidate();
    object.traverse((o) => {
      if (o.geometry) o.geometry.dispose();
    });
  }

  /**
   * Draws a scene JSON: obstacles (toggle `obstacles`), the workspace box, the safe region
   * (needs the robot for its default radius) and the coverage goal if any.
   */
  showScene(scene, robot) {
    this.invalidate();
    this.world.remove(this.sceneGroup);
    this.sceneGroup = new THREE.Group();
    this.world.add(this.sceneGroup);
    this.obstacles = new THREE.Group();
    const material = new THREE.MeshLambertMaterial({ color: kObstacleColor, transparent: true, opacity: 0.85 });
    for (const o of scene.obstacles || []) {
      const g = obstacleGeometry(o);
      if (!g) continue;
      const mesh = new THREE.Mesh(g, material);
      mesh.name = o.name || o.type;
      mesh.matrixAutoUpdate = false;
      mesh.matrix.copy(toMatrix4(originPose(o.pose)));
      this.obstacles.add(mesh);
    }
    this.sceneGroup.add(this.obstacles);

    const ws = scene.workspace;
    if (ws) {
      const box = new THREE.Box3(new THREE.Vector3(...ws.min), new THREE.Vector3(...ws.max));
      this.sceneGroup.add(new THREE.Box3Helper(box, 0x44505c));
      const floor = new THREE.Mesh(new THREE.PlaneGeometry(ws.max[0] - ws.min[0], ws.max[1] - ws.min[1]),
                                   new THREE.MeshLambertMaterial({ color: 0xd5dbe2, side: THREE.DoubleSide }));
      floor.position.set((ws.min[0] + ws.max[0]) / 2, (ws.min[1] + ws.max[1]) / 2, ws.min[2] - 0.001);
      this.sceneGroup.add(floor);
      const c = [(ws.min[0] + ws.max[0]) / 2, (ws.min[1] + ws.max[1]) / 2, (ws.min[2] + ws.max[2]) / 2];
      const span = Math.max(...ws.max.map((v, i) => v - ws.min[i]));
      this.lookAt([c[0] + 1.6 * span, c[1] - 1.5 * span, c[2] + 0.9 * span], c);
    }
    const safe = safeRegion(scene, robot);
    if (safe && safe.radius > 0) {
      const s = new THREE.Mesh(new THREE.SphereGeometry(safe.radius, 24, 12),
                               new THREE.MeshBasicMaterial({ color: 0x2e7d32, wireframe: true, transparent: true, opacity: 0.35 }));
      s.position.set(...safe.center);
      s.name = 'safe_region';
      this.sceneGroup.add(s);
    }
    const goal = scene.coverage_goal;
    if (goal && goal.min && goal.max) {
      const b = new THREE.Box3(new THREE.Vector3(...goal.min), new THREE.Vector3(...goal.max));
      this.sceneGroup.add(new THREE.Box3Helper(b, 0xd08c1e));
    }
  }

  setObstaclesVisible(v) {
    if (this.obstacles) this.obstacles.visible = v;
    this.invalidate();
  }
}

/** The arm drawn as its collision capsules, posed by Kinematics. */
export class ArmView {
  constructor(kinematics, basePose, { color = 0xe07b39, opacity = 1 } = {}) {
    this.k = kinematics;
    this.base = basePose;
    this.group = new THREE.Group();
    const material = new THREE.MeshLambertMaterial({ color, transparent: opacity < 1, opacity });
    const q0 = kinematics.limits().map(([lo, hi]) => Math.min(Math.max(0, lo), hi));
    this.meshes = kinematics.capsules(q0, basePose).map((c) => {
      const len = Math.hypot(c.to[0] - c.from[0], c.to[1] - c.from[1], c.to[2] - c.from[2]);
      const g = len > 1e-9 ? new THREE.CapsuleGeometry(c.radius, len, 6, 16) : new THREE.SphereGeometry(c.radius, 16, 8);
      const m = new THREE.Mesh(g, material);
      this.group.add(m);
      return m;
    });
    const shoulder = new THREE.Mesh(new THREE.SphereGeometry(0.06, 16, 8), new THREE.MeshLambertMaterial({ color: 0x44505c }));
    shoulder.position.set(...translation(basePose));
    this.group.add(shoulder);
  }

  /** Poses the capsules for planning joint values q [rad]. */
  setPose(q) {
    this.q = q.slice();
    const up = new THREE.Vector3(0, 1, 0);
    this.k.capsules(q, this.base).forEach((c, i) => {
      const m = this.meshes[i];
      const a = new THREE.Vector3(...c.from), b = new THREE.Vector3(...c.to);
      m.position.copy(a).add(b).multiplyScalar(0.5);
      const d = b.sub(a);
      if (d.lengthSq() > 1e-18) m.quaternion.setFromUnitVectors(up, d.normalize());
    });
  }
}

/** The sensor's viewing pyramid (apex at the sensor, looking along its +z) as lines. */
export class FrustumView {
  constructor(kinematics, basePose, length) {
    this.k = kinematics;
    this.base = basePose;
    const s = kinematics.robot.sensor || {};
    this.length = length ?? Math.min(s.max_range || 1, 1.0);
    this.tx = Math.tan((s.fov_horizontal || 0.8) / 2);
    this.ty = Math.tan((s.fov_vertical || 0.8) / 2);
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(16 * 3), 3));
    this.object = new THREE.LineSegments(this.geometry, new THREE.LineBasicMaterial({ color: 0x1565c0 }));
    this.object.frustumCulled = false;
  }

  setPose(q) {
    const X = this.k.sensorPose(q, this.base);
    const o = translation(X);
    const L = this.length;
    const c = [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([sx, sy]) => transformPoint(X, [sx * this.tx * L, sy * this.ty * L, L]));
    const pts = [];
    for (let i = 0; i < 4; ++i) pts.push(o, c[i], c[i], c[(i + 1) % 4]);
    const pos = this.geometry.attributes.position;
    pts.forEach((p, i) => pos.setXYZ(i, p[0], p[1], p[2]));
    pos.needsUpdate = true;
  }
}

/** A polyline through the tool positions of a joint path [[q...]...]. */
export function toolPathLine(kinematics, basePose, path, color = 0x6a1b9a) {
  const pts = [];
  for (let i = 0; i + 1 < path.length; ++i) {
    for (let s = 0; s < 8; ++s) {
      const t = s / 8;
      pts.push(translation(kinematics.toolPose(path[i].map((v, j) => v + t * (path[i + 1][j] - v)), basePose)));
    }
  }
  if (path.length) pts.push(translation(kinematics.toolPose(path[path.length - 1], basePose)));
  const g = new THREE.BufferGeometry().setFromPoints(pts.map((p) => new THREE.Vector3(...p)));
  const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color }));
  line.frustumCulled = false;
  return line;
}
