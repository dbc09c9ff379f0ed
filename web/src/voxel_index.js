// Bookkeeping of voxels drawn as instances, without any rendering: one InstanceSlots per
// voxel state keeps a dense slot array (slot → packed key) and its inverse (key → slot), with
// swap-remove, and records which slots changed since the last flush so the renderer uploads
// only those. VoxelIndex routes a change set to the slots of each state.

import { VoxelState } from './stream_decoder.js';

/** Dense instance slots with an inverse map; removal moves the last slot into the hole. */
export class InstanceSlots {
  constructor() {
    this.keys = [];           // slot → packed key
    this.slotOf = new Map();  // packed key → slot
    this.dirty = [];          // slots written since the last takeDirty() (may repeat)
    this.dirtyLo = Infinity;  // smallest such slot
    this.dirtyHi = -1;        // largest such slot
  }

  get size() {
    return this.keys.length;
  }

  has(key) {
    return this.slotOf.has(key);
  }

  markDirty(slot) {
    this.dirty.push(slot);
    if (slot < this.dirtyLo) this.dirtyLo = slot;
    if (slot > this.dirtyHi) this.dirtyHi = slot;
  }

  /** Adds key (no-op if present); returns its slot. */
  add(key) {
    const existing = this.slotOf.get(key);
    if (existing !== undefined) return existing;
    const slot = this.keys.length;
    this.keys.push(key);
    this.slotOf.set(key, slot);
    this.markDirty(slot);
    return slot;
  }

  /** Removes key if present: the last slot's key moves into its slot. Returns whether it was. */
  remove(key) {
    const slot = this.slotOf.get(key);
    if (slot === undefined) return false;
    const last = this.keys.length - 1;
    const moved = this.keys[last];
    this.keys.pop();
    this.slotOf.delete(key);
    if (slot !== last) {
      this.keys[slot] = moved;
      this.slotOf.set(moved, slot);
      this.markDirty(slot);
    }
    return true;
  }

  clear() {
    this.keys.length = 0;
    this.slotOf.clear();
    this.dirty = [];
    this.dirtyLo = Infinity;
    this.dirtyHi = -1;
  }

  /**
   * The slots written since the last call, still in use, and their range [lo, hi] (lo > hi
   * when none); then resets.
   */
  takeDirty() {
    const n = this.keys.length;
    const slots = [...new Set(this.dirty)].filter((s) => s < n);
    const range = { lo: this.dirtyLo, hi: Math.min(this.dirtyHi, n - 1), slots };
    this.dirty = [];
    this.dirtyLo = Infinity;
    this.dirtyHi = -1;
    return range;
  }
}

/** The drawn states, each with its own instance slots. */
export const kDrawnStates = [VoxelState.kOccupied, VoxelState.kFree, VoxelState.kUnknown];

/** Current state of every known voxel, and the instance slots of each drawn state. */
export class VoxelIndex {
  constructor() {
    this.stateOf = new Map();  // packed key → state
    this.layers = new Map(kDrawnStates.map((s) => [s, new InstanceSlots()]));
  }

  /** Number of voxels in state s. */
  count(s) {
    return this.layers.get(s).size;
  }

  clear() {
    this.stateOf.clear();
    for (const l of this.layers.values()) l.clear();
  }

  /**
   * Applies one decoded change set (see decodeVoxelFrame): packedKeys[i] takes states[i].
   * Returns the number of voxels whose state changed.
   */
  apply(packedKeys, states) {
    let changed = 0;
    for (let i = 0; i < packedKeys.length; ++i) {
      const key = packedKeys[i];
      const next = states[i];
      const prev = this.stateOf.get(key);
      if (prev === next) continue;
      if (prev !== undefined) this.layers.get(prev).remove(key);
      this.stateOf.set(key, next);
      this.layers.get(next).add(key);
      ++changed;
    }
    return changed;
  }
}
