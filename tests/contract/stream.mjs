// A WebSocket viewer of a run stream that records every frame in order and decodes the
// binary voxel frames (api/schemas/stream.schema.json, api/README.md).
import assert from 'node:assert/strict';
import WebSocket from 'ws';
import { validateStream } from './contract.mjs';

export const kVoxelChanges = 1;
export const kVoxelSnapshot = 2;
const kHeaderBytes = 9;
const kRecordBytes = 7;

/** Decodes a binary voxel frame: {kind, seq, voxels: [[x, y, z, state], ...]}. */
export function decodeVoxelFrame(buf) {
  assert.ok(buf.length >= kHeaderBytes, `a voxel frame has a ${kHeaderBytes}-byte header`);
  const dv = new DataView(buf.buffer, buf.byteOffset, buf.byteLength);
  const kind = dv.getUint8(0);
  const seq = dv.getUint32(1, true);
  const count = dv.getUint32(5, true);
  assert.ok(kind === kVoxelChanges || kind === kVoxelSnapshot, `voxel frame kind ${kind}`);
  assert.equal(buf.length, kHeaderBytes + kRecordBytes * count, 'voxel frame size = 9 + 7·count');
  const voxels = [];
  for (let i = 0; i < count; ++i) {
    const o = kHeaderBytes + kRecordBytes * i;
    const state = dv.getUint8(o + 6);
    assert.ok(state <= 2, `voxel state ${state}`);
    voxels.push([dv.getUint16(o, true), dv.getUint16(o + 2, true), dv.getUint16(o + 4, true), state]);
  }
  return { kind, seq, voxels };
}

/** Voxels [x, y, z, state] as a Map "x,y,z" → state. */
export function voxelMap(voxels) {
  return new Map(voxels.map(([x, y, z, s]) => [`${x},${y},${z}`, s]));
}

/**
 * Connects to a run's stream and records frames: each {binary, seq, type, message | voxel}.
 * Checks as they arrive that text frames follow the stream schema and that sequence numbers
 * run hello/snapshot/voxel set (all N) then N+1, N+2, ... (a resync starts a new snapshot).
 */
export class Viewer {
  constructor(url, options = {}) {
    this.frames = [];
    this.errors = [];
    this.closed = false;
    this.waiters = [];
    this.ws = new WebSocket(url, options.protocols ?? [], options);
    this.opened = new Promise((resolve, reject) => {
      this.ws.once('open', resolve);
      this.ws.once('error', reject);
      this.ws.once('unexpected-response', (req, res) => reject(new Error(`upgrade refused: ${res.statusCode}`)));
    });
    this.ws.on('message', (data, isBinary) => this.onFrame(data, isBinary));
    this.ws.on('close', () => { this.closed = true; this.wake(); });
  }

  onFrame(data, isBinary) {
    try {
      let frame;
      if (isBinary) {
        const voxel = decodeVoxelFrame(data);
        frame = { binary: true, seq: voxel.seq, type: voxel.kind === kVoxelSnapshot ? 'voxel_set' : 'voxels', voxel };
      } else {
        const message = JSON.parse(data.toString());
        validateStream(message, `stream ${message.type} frame`);
        frame = { binary: false, seq: message.seq, type: message.type, message };
      }
      this.checkOrder(frame);
      this.frames.push(frame);
    } catch (e) {
      this.errors.push(e);
    }
    this.wake();
  }

  checkOrder(frame) {
    const prev = this.frames.at(-1);
    if (!prev) {
      assert.equal(frame.type, 'hello', 'the first frame is hello');
      return;
    }
    if (prev.type === 'hello') {
      assert.equal(frame.type, 'snapshot', 'hello is followed by a snapshot');
      assert.equal(frame.seq, prev.seq);
    } else if (prev.type === 'resync') {
      assert.equal(frame.type, 'snapshot', 'resync is followed by a snapshot');
      assert.equal(frame.seq, prev.seq);
    } else if (prev.type === 'snapshot') {
      assert.equal(frame.type, 'voxel_set', 'a snapshot is followed by its voxel set');
      assert.equal(frame.seq, prev.seq);
      assert.equal(frame.voxel.voxels.length, prev.message.voxels, 'the snapshot counts its voxels');
    } else if (frame.type !== 'resync') {
      assert.equal(frame.seq, prev.seq + 1, `live frames are numbered in order (${frame.type})`);
    }
  }

  wake() {
    for (const w of this.waiters.splice(0)) w();
  }

  /** Resolves when `predicate(frames)` holds; rejects after `timeoutMs` or on close. */
  async waitFor(predicate, what, timeoutMs = 60000) {
    const deadline = Date.now() + timeoutMs;
    for (;;) {
      if (this.errors.length > 0) throw this.errors[0];
      if (predicate(this.frames)) return;
      if (this.closed) throw new Error(`stream closed before ${what}`);
      const left = deadline - Date.now();
      if (left <= 0) throw new Error(`timed out waiting for ${what}`);
      await new Promise((resolve) => {
        const timer = setTimeout(resolve, left);
        this.waiters.push(() => { clearTimeout(timer); resolve(); });
      });
    }
  }

  waitForType(type, what = type, timeoutMs) {
    return this.waitFor((fs) => fs.some((f) => f.type === type), what, timeoutMs);
  }

  /** The voxel state the frames describe as of sequence number `seq` (default: all). */
  voxelsAt(seq = Infinity) {
    let state = new Map();
    for (const f of this.frames) {
      if (!f.binary || f.seq > seq) continue;
      if (f.voxel.kind === kVoxelSnapshot) state = voxelMap(f.voxel.voxels);
      else for (const [k, s] of voxelMap(f.voxel.voxels)) state.set(k, s);
    }
    return state;
  }

  close() {
    this.ws.close();
  }
}
