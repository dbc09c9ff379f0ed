// The octree drawn as one THREE.InstancedMesh per voxel state (occupied, free, unknown),
// updated in place from change sets: VoxelIndex keeps key → slot with swap-remove, and only the
// slots written since the last frame are uploaded (attribute update ranges).

import * as THREE from 'three';

import { VoxelState, keyToCoord, packKey, unpackKey } from './stream_decoder.js';
import { VoxelIndex, kDrawnStates } from './voxel_index.js';

const kStyle = {
  [VoxelState.kOccupied]: { color: 0xc0392b, opacity: 1.0, visible: true, label: 'occupied' },
  [VoxelState.kFree]: { color: 0x66bb6a, opacity: 0.2, visible: false, label: 'free' },
  [VoxelState.kUnknown]: { color: 0x607d8b, opacity: 0.25, visible: false, label: 'unknown' },
};

export class VoxelView {
  constructor(resolution = 0.05) {
    this.group = new THREE.Group();
    this.index = new VoxelIndex();
    this.resolution = resolution;
    this.geometry = new THREE.BoxGeometry(1, 1, 1);
    this.meshes = new Map();
    for (const s of kDrawnStates) this.meshes.set(s, this.makeMesh(s, 1024));
    this.pending = false;
  }

  static style(state) {
    return kStyle[state];
  }

  makeMesh(state, capacity) {
    const st = kStyle[state];
    const material = new THREE.MeshLambertMaterial({ color: st.color, transparent: st.opacity < 1,
                                                     opacity: st.opacity, depthWrite: st.opacity >= 1 });
    const mesh = new THREE.InstancedMesh(this.geometry, material, capacity);
    mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    mesh.count = 0;
    mesh.frustumCulled = false;
    mesh.visible = this.meshes.get(state)?.visible ?? st.visible;
    mesh.name = `voxels_${st.label}`;
    this.group.add(mesh);
    return mesh;
  }

  /** Clears every voxel; resolution [m] of the map that follows. */
  reset(resolution = this.resolution) {
    this.resolution = resolution;
    this.index.clear();
    for (const m of this.meshes.values()) m.count = 0;
  }

  /** Applies a decoded binary frame (decodeVoxelFrame) and uploads what changed. */
  applyFrame(frame) {
    const packed = new Array(frame.count);
    for (let i = 0; i < frame.count; ++i) {
      packed[i] = packKey(frame.keys[3 * i], frame.keys[3 * i + 1], frame.keys[3 * i + 2]);
    }
    const changed = this.index.apply(packed, frame.states);
    this.sync();
    return changed;
  }

  /** Writes the matrices of dirty slots into each InstancedMesh, growing it when full. */
  sync() {
    const m4 = new THREE.Matrix4();
    const r = this.resolution;
    for (const s of kDrawnStates) {
      const slots = this.index.layers.get(s);
      let mesh = this.meshes.get(s);
      let { lo, hi, slots: dirty } = slots.takeDirty();
      if (slots.size > mesh.instanceMatrix.count) {
        const old = mesh;
        this.group.remove(old);
        old.dispose();
        old.material.dispose();
        mesh = this.makeMesh(s, Math.max(2 * old.instanceMatrix.count, slots.size));
        mesh.visible = old.visible;
        this.meshes.set(s, mesh);
        lo = 0;
        hi = slots.size - 1;
        dirty = slots.keys.map((_, i) => i);
      }
      for (const i of dirty) {
        const [x, y, z] = unpackKey(slots.keys[i]);
        m4.makeScale(r, r, r).setPosition(keyToCoord(x, r), keyToCoord(y, r), keyToCoord(z, r));
        mesh.setMatrixAt(i, m4);
      }
      mesh.count = slots.size;
      if (lo <= hi) {
        // Several syncs may happen before the next upload: add ranges, three.js clears them
        // once uploaded.
        const attr = mesh.instanceMatrix;
        attr.addUpdateRange(lo * 16, (hi - lo + 1) * 16);
        attr.needsUpdate = true;
      }
    }
  }

  setVisible(state, v) {
    this.meshes.get(state).visible = v;
  }

  /** Instances each InstancedMesh draws {occupied, free, unknown} (its count, not the index's). */
  drawnCounts() {
    const out = {};
    for (const s of kDrawnStates) out[kStyle[s].label] = this.meshes.get(s).count;
    return out;
  }

  /** Voxels drawn per state {occupied, free, unknown}. */
  counts() {
    const out = {};
    for (const s of kDrawnStates) out[kStyle[s].label] = this.index.count(s);
    return out;
  }
}
