// Decoder of the run stream's binary frames (GET /api/v1/runs/{id}/stream).
//
// Layout, little-endian, no padding:
//   offset 0  u8   kind    1 = voxel changes (apply on top of the current map),
//                          2 = voxel snapshot chunk (part of a snapshot: after `hello` or
//                              `resync` the map is cleared and rebuilt from these chunks)
//   offset 1  u32  seq     the stream's sequence number, shared with the text frames
//   offset 5  u32  count   number of voxel records that follow
//   offset 9  count × 7 bytes: u16 key_x, u16 key_y, u16 key_z (OctoMap OcTreeKey), u8 state
// States: 0 = unknown, 1 = free, 2 = occupied (tauex::VoxelState).
// A frame is exactly 9 + 7·count bytes long.

export const FrameKind = Object.freeze({ kChanges: 1, kSnapshot: 2 });
export const VoxelState = Object.freeze({ kUnknown: 0, kFree: 1, kOccupied: 2 });

export const kHeaderBytes = 9;
export const kRecordBytes = 7;

/** A malformed binary frame; `reason` is a stable short code. */
export class StreamDecodeError extends Error {
  constructor(reason, message) {
    super(message);
    this.name = 'StreamDecodeError';
    this.reason = reason;
  }
}

function asBytes(data) {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  throw new StreamDecodeError('not_binary', 'binary frame must be an ArrayBuffer or a typed array');
}

/**
 * Decodes one binary frame.
 * @param {ArrayBuffer|ArrayBufferView} data the frame's bytes
 * @returns {{kind: number, seq: number, count: number, keys: Uint16Array, states: Uint8Array}}
 *   keys holds 3·count values (x, y, z per voxel), states count values.
 * @throws {StreamDecodeError} on a short frame, a length that disagrees with count, an
 *   unknown kind or an unknown state.
 */
export function decodeVoxelFrame(data) {
  const bytes = asBytes(data);
  if (bytes.byteLength < kHeaderBytes) {
    throw new StreamDecodeError('short_header',
        `binary frame of ${bytes.byteLength} bytes is shorter than its ${kHeaderBytes}-byte header`);
  }
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const kind = view.getUint8(0);
  if (kind !== FrameKind.kChanges && kind !== FrameKind.kSnapshot) {
    throw new StreamDecodeError('unknown_kind', `unknown binary frame kind ${kind}`);
  }
  const seq = view.getUint32(1, true);
  const count = view.getUint32(5, true);
  const expected = kHeaderBytes + kRecordBytes * count;
  if (bytes.byteLength !== expected) {
    throw new StreamDecodeError('length_mismatch',
        `binary frame declares ${count} voxels (${expected} bytes) but has ${bytes.byteLength} bytes`);
  }
  const keys = new Uint16Array(3 * count);
  const states = new Uint8Array(count);
  for (let i = 0, o = kHeaderBytes; i < count; ++i, o += kRecordBytes) {
    keys[3 * i] = view.getUint16(o, true);
    keys[3 * i + 1] = view.getUint16(o + 2, true);
    keys[3 * i + 2] = view.getUint16(o + 4, true);
    const s = view.getUint8(o + 6);
    if (s > VoxelState.kOccupied) {
      throw new StreamDecodeError('unknown_state', `voxel ${i} has unknown state ${s}`);
    }
    states[i] = s;
  }
  return { kind, seq, count, keys, states };
}

/** Packs the OctoMap key (x, y, z), each 0..65535, into one safe integer. */
export function packKey(x, y, z) {
  return x + 65536 * (y + 65536 * z);
}

/** Inverse of packKey: [x, y, z]. */
export function unpackKey(k) {
  const x = k % 65536;
  const yz = (k - x) / 65536;
  const y = yz % 65536;
  return [x, y, (yz - y) / 65536];
}

/**
 * Centre [m] of the voxel with OctoMap key value `key` along one axis for a tree of depth 16:
 * (key − 32768 + 0.5) · resolution, as OcTreeKey → coordinate in OctoMap.
 */
export function keyToCoord(key, resolution) {
  return (key - 32768 + 0.5) * resolution;
}
