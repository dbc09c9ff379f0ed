// Every call the client makes to the tauex API (/api/v1, see api/openapi.yaml). Responses are
// turned into the client's shapes by shapes.js; errors become ApiError.

import * as shapes from './shapes.js';

export const kBase = '/api/v1';

/** A failed call: `problem` is the RFC 9457 body, `missing` tells an absent endpoint. */
export class ApiError extends Error {
  constructor(what, problem, { offline = false } = {}) {
    const missing = (problem.status === 404 && (!problem.code || problem.code === 'not_found')) ||
        problem.status === 501 || problem.status === 405;
    super(offline ? `${what}: the server is not reachable`
          : missing ? `${what}: this server does not offer it (HTTP ${problem.status})`
          : `${what}: ${problem.title}${problem.detail ? ` — ${problem.detail}` : ''}`);
    this.name = 'ApiError';
    this.problem = problem;
    this.offline = offline;
    this.missing = missing;
  }
}

/** The bearer token for servers started with --token (?token= in the page URL, remembered). */
export function token() {
  try {
    const fromUrl = new URLSearchParams(window.location.search).get('token');
    if (fromUrl) window.localStorage.setItem('tauex.token', fromUrl);
    return fromUrl || window.localStorage.getItem('tauex.token') || '';
  } catch {
    return '';
  }
}

async function call(what, method, path, body) {
  const headers = { Accept: 'application/json' };
  const t = token();
  if (t) headers.Authorization = `Bearer ${t}`;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  let res;
  try {
    res = await fetch(kBase + path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  } catch {
    throw new ApiError(what, shapes.problem(null, 0), { offline: true });
  }
  const type = res.headers.get('Content-Type') || '';
  const parsed = type.includes('json') ? await res.json().catch(() => null) : null;
  if (!res.ok) throw new ApiError(what, shapes.problem(parsed, res.status));
  return { body: parsed, location: res.headers.get('Location') };
}

const get = (what, path) => call(what, 'GET', path).then((r) => r.body);
const enc = encodeURIComponent;

export const health = () => get('server health', '/health');
export const robots = () => get('robots', '/robots').then((b) => shapes.listItems(b, 'robots').map(shapes.summary));
export const robot = (id) => get(`robot ${id}`, `/robots/${enc(id)}`);
export const scenes = () => get('scenes', '/scenes').then((b) => shapes.listItems(b, 'scenes').map(shapes.summary));
export const scene = (id) => get(`scene ${id}`, `/scenes/${enc(id)}`);
export const algorithms = () =>
  get('algorithms', '/algorithms').then((b) => shapes.listItems(b, 'algorithms').map(shapes.algorithm));

/** Starts a run ({kind, robot, scene, algorithm, params, budget, seed, label}); returns its id. */
export async function startRun(request) {
  const r = await call('start run', 'POST', '/runs', request);
  if (r.body && r.body.id) return String(r.body.id);
  return r.location ? r.location.split('/').pop() : '';
}

/** Runs, newest first: {runs, next}. */
export async function runs({ limit = 50, cursor = null, status = null } = {}) {
  const q = new URLSearchParams({ limit: String(limit) });
  if (cursor) q.set('cursor', cursor);
  if (status) q.set('status', status);
  const b = await get('runs', `/runs?${q}`);
  return { runs: shapes.listItems(b, 'runs').map(shapes.run), next: shapes.nextCursor(b) };
}

export const run = (id) => get(`run ${id}`, `/runs/${enc(id)}`).then(shapes.run);
export const cancelRun = (id) => call(`cancel run ${id}`, 'POST', `/runs/${enc(id)}/cancel`, {});
export const trace = (id) => get(`trace of run ${id}`, `/runs/${enc(id)}/trace`).then(shapes.trace);

/** Executed joint samples [{t [s], q [rad]}] of a run. */
export const trajectory = (id) =>
  get(`trajectory of run ${id}`, `/runs/${enc(id)}/trajectory`).then((b) => shapes.jointSamples(b || {}));

/** The run's current map as {resolution [m], frame} (frame as decodeVoxelFrame returns it). */
export const mapVoxels = (id) => get(`map of run ${id}`, `/runs/${enc(id)}/map?format=voxels`).then(shapes.voxelList);

/** One motion plan (synchronous): see shapes.planResult for the answer. */
export const plan = (request) => call('plan', 'POST', '/plans', request).then((r) => shapes.planResult(r.body || {}));

/** Download links of a run's results. */
export function downloads(id) {
  const base = `${kBase}/runs/${enc(id)}`;
  return [
    { label: 'octree (.bt)', href: `${base}/map?format=bt`, file: `${id}.bt` },
    { label: 'trace (CSV)', href: `${base}/trace?format=csv`, file: `${id}_trace.csv` },
    { label: 'trajectory (CSV)', href: `${base}/trajectory?format=csv`, file: `${id}_trajectory.csv` },
  ];
}

/** WebSocket URL and subprotocols of a run's stream. */
export function streamEndpoint(id) {
  const proto = window.location.protocol === 'https:' ? 'wss:' : 'ws:';
  const t = token();
  return { url: `${proto}//${window.location.host}${kBase}/runs/${enc(id)}/stream`, protocols: t ? ['bearer', t] : undefined };
}
