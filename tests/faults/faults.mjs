// Helpers of the fault tests: the real `tauex serve` (tests/contract/server.mjs), raw HTTP over
// sockets (for Host headers and upgrades that fetch does not send), the server's memory from
// /proc, the database checked with the sqlite3 shell, and a seeded random source.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';

export { makeDataDir, startServer, stopAllServers, tauexBin } from '../contract/server.mjs';

// A small exploration of E1 (seconds).
export const kSmall = { K: 20, max_iterations: 3, resolution: 0.08, gain_stride: 6 };
// Long: fine voxels, many candidates and the Simbody plant keep a run going for about ten seconds.
export const kLong = {
  K: 200, max_iterations: 100000, resolution: 0.04, gain_stride: 6, dynamics: 'simbody',
};
export const kTerminal = ['succeeded', 'failed', 'canceled', 'interrupted'];

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** mulberry32: the same sequence for the same seed. */
export function seededRandom(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

export function postJson(url, body) {
  return fetch(url, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: typeof body === 'string' ? body : JSON.stringify(body),
  });
}

/** Polls `get` until `done(value)`; fails after `timeoutMs`. */
export async function poll(get, done, what, timeoutMs = 60000) {
  const deadline = Date.now() + timeoutMs;
  let last;
  while (Date.now() < deadline) {
    last = await get();
    if (done(last)) return last;
    await sleep(50);
  }
  assert.fail(`timed out waiting for ${what}; last: ${JSON.stringify(last)?.slice(0, 500)}`);
}

export async function getJson(url) {
  const res = await fetch(url);
  return { status: res.status, body: await res.json() };
}

export async function startRun(base, params, seed = 1) {
  const res = await postJson(`${base}/runs`, {
    kind: 'exploration', scene: 'E1', algorithm: 'exp_tau_rrt_star', params, seed, label: 'faults',
  });
  const body = await res.json();
  assert.equal(res.status, 202, JSON.stringify(body));
  return body;
}

export function waitForRun(base, id, done, what, timeoutMs = 60000) {
  return poll(async () => (await getJson(`${base}/runs/${id}`)).body, done, `run ${id}: ${what}`,
              timeoutMs);
}

/**
 * Sends `text` on a new connection to 127.0.0.1:port and resolves to the response head
 * ({status, headers, body}) once a complete response (by Content-Length) or the close came.
 */
export function rawRequest(port, text, { timeoutMs = 10000 } = {}) {
  return new Promise((resolve, reject) => {
    const socket = net.connect(port, '127.0.0.1');
    let data = Buffer.alloc(0);
    const timer = setTimeout(() => {
      socket.destroy();
      reject(new Error(`no response to ${text.split('\r\n')[0]}`));
    }, timeoutMs);
    const finish = () => {
      clearTimeout(timer);
      socket.destroy();
      resolve(parseResponse(data.toString('latin1')));
    };
    socket.on('connect', () => socket.write(text));
    socket.on('data', (chunk) => {
      data = Buffer.concat([data, chunk]);
      const r = parseResponse(data.toString('latin1'));
      if (r && (r.status === 101 || r.complete)) finish();
    });
    socket.on('error', () => {});
    socket.on('close', finish);
  });
}

export function parseResponse(text) {
  const end = text.indexOf('\r\n\r\n');
  if (end < 0) return null;
  const [statusLine, ...lines] = text.slice(0, end).split('\r\n');
  const headers = {};
  for (const l of lines) {
    const i = l.indexOf(':');
    headers[l.slice(0, i).trim().toLowerCase()] = l.slice(i + 1).trim();
  }
  const body = text.slice(end + 4);
  const length = Number(headers['content-length'] ?? NaN);
  return { status: Number(statusLine.split(' ')[1]), headers, body,
           complete: Number.isFinite(length) && Buffer.byteLength(body, 'latin1') >= length };
}

export function httpGet(target, host) {
  return `GET ${target} HTTP/1.1\r\nHost: ${host}\r\nConnection: close\r\n\r\n`;
}

export function upgradeRequest(target, host, extra = '') {
  return `GET ${target} HTTP/1.1\r\nHost: ${host}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
         'Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n' +
         `${extra}\r\n`;
}

/** The server process's resident memory and its peak so far [kB]. */
export function memoryKb(pid) {
  const status = fs.readFileSync(`/proc/${pid}/status`, 'utf8');
  const field = (name) => Number(status.match(new RegExp(`${name}:\\s+(\\d+)`))[1]);
  return { rss: field('VmRSS'), peak: field('VmHWM') };
}

/** PRAGMA integrity_check of a data directory's database (server stopped or not). */
export function integrityCheck(dataDir) {
  return execFileSync('sqlite3', [path.join(dataDir, 'tauex.db'), 'PRAGMA integrity_check;'],
                      { encoding: 'utf8' }).trim();
}

export function sqlite(dataDir, sql) {
  return execFileSync('sqlite3', ['-json', path.join(dataDir, 'tauex.db'), sql],
                      { encoding: 'utf8' }).trim();
}

/** The LD_PRELOAD library of write_fail_shim.c (built with the tests; CMake passes its path). */
export const writeFailShim = process.env.TAUEX_WRITE_FAIL_SHIM ??
  path.resolve(import.meta.dirname, '../../build/ci/lib/libtauex_write_fail_shim.so');

export const isRoot = typeof process.getuid === 'function' && process.getuid() === 0;
