// WebSocket viewers of one run's stream, for tests/bench/load.sh.
//
//   node tests/bench/load_viewers.mjs URL RUN_ID VIEWERS TIMEOUT_S
//
// Opens VIEWERS streams of the run at once and reads each until its `finished` message (or
// TIMEOUT_S). Every frame (text JSON or binary voxel frame: u8 kind, u32 seq little-endian,
// ...) carries a sequence number; after hello + snapshot + voxel set at seq N, a viewer must
// see N+1, N+2, ... with no gap, no repeat and no resync. The stream carries no server
// timestamps, so lag is measured against the first viewer that received a frame (all viewers
// live in this one process and share its clock): lag(viewer, seq) = its receive time − the
// earliest receive time of seq. Prints one JSON object on stdout.
import { createRequire } from 'node:module';
import { performance } from 'node:perf_hooks';

const require = createRequire(import.meta.url);
const WebSocket = require('../contract/node_modules/ws');

const [base, runId, viewersArg, timeoutArg] = process.argv.slice(2);
const viewers = Number(viewersArg ?? 20);
const timeoutMs = Number(timeoutArg ?? 300) * 1000;
const url = `${base.replace(/^http/, 'ws')}/api/v1/runs/${runId}/stream`;

const firstSeen = new Map(); // seq -> earliest receive time [ms]
const results = [];

function seqOf(data, isBinary) {
  if (isBinary) return data.readUInt32LE(1);
  return JSON.parse(data.toString()).seq;
}

function viewer(index) {
  return new Promise((resolve) => {
    const r = {
      index, frames: 0, bytes: 0, snapshot_seq: null, last_seq: null, finished: false,
      gaps: 0, resyncs: 0, errors: [], receipts: [], hello_ms: null, finished_ms: null,
    };
    const ws = new WebSocket(url);
    ws.binaryType = 'nodebuffer';
    const timer = setTimeout(() => {
      r.errors.push('timeout');
      ws.terminate();
    }, timeoutMs);
    let header = 0; // hello, snapshot, voxel set
    ws.on('message', (data, isBinary) => {
      const now = performance.now();
      r.frames += 1;
      r.bytes += data.length;
      let msg = null;
      if (!isBinary) msg = JSON.parse(data.toString());
      const seq = isBinary ? data.readUInt32LE(1) : msg.seq;
      if (header < 3) {
        const expected = ['hello', 'snapshot', 'voxels'][header];
        const got = isBinary ? (data[0] === 2 ? 'voxels' : `binary kind ${data[0]}`) : msg.type;
        if (got !== expected) r.errors.push(`expected ${expected}, got ${got}`);
        if (header === 0) {
          r.snapshot_seq = seq;
          r.hello_ms = now;
        }
        else if (seq !== r.snapshot_seq) r.errors.push(`${got} at seq ${seq} != ${r.snapshot_seq}`);
        r.last_seq = seq;
        header += 1;
        if (msg && msg.type === 'snapshot' && msg.finished !== null) {
          // The run ended before this viewer joined: nothing live will follow.
          r.errors.push('joined after the run finished');
          ws.close();
        }
        return;
      }
      if (msg && msg.type === 'resync') r.resyncs += 1;
      if (seq !== r.last_seq + 1) r.gaps += 1;
      r.last_seq = seq;
      r.receipts.push([seq, now]);
      if (!firstSeen.has(seq) || firstSeen.get(seq) > now) firstSeen.set(seq, now);
      if (msg && msg.type === 'finished') {
        r.finished = true;
        r.finished_ms = now;
        clearTimeout(timer);
        ws.close();
      }
    });
    ws.on('error', (e) => r.errors.push(String(e.message ?? e)));
    ws.on('close', () => {
      clearTimeout(timer);
      results.push(r);
      resolve();
    });
  });
}

const t0 = performance.now();
await Promise.all(Array.from({ length: viewers }, (_, i) => viewer(i)));

let maxLag = 0;
let lagSum = 0;
let lagCount = 0;
const lags = [];
for (const r of results) {
  for (const [seq, t] of r.receipts) {
    const lag = t - firstSeen.get(seq);
    lags.push(lag);
    lagSum += lag;
    lagCount += 1;
    if (lag > maxLag) maxLag = lag;
  }
}
lags.sort((a, b) => a - b);
const pct = (p) => (lags.length ? lags[Math.min(lags.length - 1, Math.floor(p * lags.length))] : 0);
const lastSeqs = new Set(results.map((r) => r.last_seq));
const everyEvent = results.every(
  (r) => r.finished && r.gaps === 0 && r.resyncs === 0 && r.errors.length === 0,
) && lastSeqs.size === 1;
console.log(JSON.stringify({
  viewers,
  every_viewer_every_event_in_order: everyEvent,
  finished: results.filter((r) => r.finished).length,
  live_frames_per_viewer: {
    min: Math.min(...results.map((r) => r.receipts.length)),
    max: Math.max(...results.map((r) => r.receipts.length)),
  },
  final_seq: [...lastSeqs],
  gaps: results.reduce((a, r) => a + r.gaps, 0),
  resyncs: results.reduce((a, r) => a + r.resyncs, 0),
  errors: results.flatMap((r) => r.errors.map((e) => `viewer ${r.index}: ${e}`)).slice(0, 10),
  bytes_per_viewer: Math.max(...results.map((r) => r.bytes)),
  lag_vs_first_viewer_ms: {
    mean: lagCount ? lagSum / lagCount : 0, p50: pct(0.5), p99: pct(0.99), max: maxLag,
  },
  stream_hello_to_finished_s: (() => {
    const r = results.find((x) => x.hello_ms !== null && x.finished_ms !== null);
    return r ? (r.finished_ms - r.hello_ms) / 1000 : null;
  })(),
  elapsed_s: (performance.now() - t0) / 1000,
}));
