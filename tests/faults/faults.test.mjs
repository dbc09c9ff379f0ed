// Fault tests of the real `tauex serve`: a data directory that fills up mid-run, kill -9 at
// seeded random moments of runs and experiments, thousands of connections that drip bytes,
// oversized expansions, DNS rebinding, every spelling of /plans, damaged stream files and the
// connection and viewer caps. Each test starts its own server on a free port with its own
// temporary data directory.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { after, describe, test } from 'node:test';
import {
  getJson, httpGet, integrityCheck, isRoot, kLong, kSmall, kTerminal, makeDataDir, memoryKb,
  poll, postJson, rawRequest, seededRandom, sleep, sqlite, startRun, startServer, stopAllServers,
  upgradeRequest, waitForRun, writeFailShim,
} from './faults.mjs';

after(stopAllServers);

/**
 * The full-disk scenario against a data directory `dataDir` that `fill()` makes full and
 * `free()` gives space again: a run that finished before is kept, a long run that is writing
 * when the disk fills up ends `failed` with `storage_full`, the server answers, a run after
 * `free()` succeeds, and the database passes `PRAGMA integrity_check`.
 */
async function fullDisk({ name, dataDir, fill, free, env }) {
  let server = await startServer(dataDir, ['--no-access-log'], { env });
  try {
    const { base } = server;
    const earlier = await startRun(base, kSmall, 1);
    const done = await waitForRun(base, earlier.id, (r) => kTerminal.includes(r.status), 'the end');
    assert.equal(done.status, 'succeeded', JSON.stringify(done));
    const earlierTrace = (await getJson(`${base}/runs/${earlier.id}/trace`)).body;

    const victim = await startRun(base, kLong, 2);
    await waitForRun(base, victim.id, (r) => r.status === 'running', 'running');
    fill();  // while the run writes its trace and trajectory
    const failed = await waitForRun(base, victim.id, (r) => kTerminal.includes(r.status), 'the end');
    assert.equal(failed.status, 'failed', JSON.stringify(failed));
    assert.equal(failed.stop_reason, 'storage_full');
    assert.match(failed.error, /^storage_full: /);

    assert.equal((await fetch(`${base}/health`)).status, 200, 'the server lives');
    const after = await getJson(`${base}/runs/${earlier.id}`);
    assert.equal(after.body.status, 'succeeded');
    assert.deepEqual(after.body.metrics, done.metrics);
    assert.deepEqual((await getJson(`${base}/runs/${earlier.id}/trace`)).body, earlierTrace);

    // While full, a new run is refused with the same code, or queued and failed with it.
    const refused = await postJson(`${base}/runs`, { scene: 'E1', params: kSmall, seed: 3 });
    const refusedBody = await refused.json();
    if (refused.status === 507) {
      assert.equal(refusedBody.code, 'storage_full');
    } else {
      assert.equal(refused.status, 202, JSON.stringify(refusedBody));
      await waitForRun(base, refusedBody.id, (r) => kTerminal.includes(r.status), 'the end');
    }

    free();
    const later = await startRun(base, kSmall, 4);
    const laterDone = await waitForRun(base, later.id, (r) => kTerminal.includes(r.status), 'the end');
    assert.equal(laterDone.status, 'succeeded', JSON.stringify(laterDone));
    assert.equal(await server.stop(), 0);
    server = null;
    assert.equal(integrityCheck(dataDir), 'ok');
    const rows = JSON.parse(sqlite(dataDir, 'SELECT id, status, stop_reason FROM runs'));
    assert.deepEqual(rows.find((r) => r.id === victim.id),
                     { id: victim.id, status: 'failed', stop_reason: 'storage_full' });
    console.log(`full disk (${name}): the run failed at progress ${failed.progress} ` +
                `with ${failed.error.slice(0, 160)}; POST /runs while full: ${refused.status}; ` +
                'the run after space came back succeeded; integrity_check ok');
  } finally {
    if (server) await server.stop('SIGKILL');
  }
}

describe('a full disk', () => {
  test('on a small tmpfs: fails the run that hits it with storage_full; the server, earlier runs and the database survive',
       { skip: isRoot ? false : 'needs root to mount a small tmpfs (the write-failure shim below runs without)' }, async () => {
    const mount = fs.mkdtempSync(path.join(os.tmpdir(), 'tauex-faults-full-'));
    execFileSync('mount', ['-t', 'tmpfs', '-o', 'size=12m', 'tmpfs', mount]);
    const filler = path.join(mount, 'filler');
    try {
      await fullDisk({
        name: 'tmpfs of 12 MiB',
        dataDir: path.join(mount, 'data'),
        fill: () => {
          const fd = fs.openSync(filler, 'w');
          const chunk = Buffer.alloc(256 * 1024, 1);
          try {
            for (;;) fs.writeSync(fd, chunk);
          } catch (e) {
            assert.equal(e.code, 'ENOSPC');
          } finally {
            fs.closeSync(fd);
          }
        },
        free: () => fs.rmSync(filler),
      });
    } finally {
      execFileSync('umount', ['-l', mount]);
      fs.rmSync(mount, { recursive: true, force: true });
    }
  });

  // Without root (and as root too, so that it is exercised): the server runs with
  // write_fail_shim.c preloaded, which makes the data directory full while a trigger file exists.
  test('through the write-failure shim: the same', {
    skip: fs.existsSync(writeFailShim) ? false : `no write-failure shim at ${writeFailShim}`,
  }, async () => {
    const dataDir = makeDataDir();
    const trigger = `${dataDir}.full`;
    try {
      await fullDisk({
        name: 'write-failure shim',
        dataDir,
        env: {
          LD_PRELOAD: writeFailShim, TAUEX_FULL_DIR: dataDir, TAUEX_FULL_TRIGGER: trigger,
          // A sanitizer build's runtime would refuse to start after another preloaded library.
          ASAN_OPTIONS: `${process.env.ASAN_OPTIONS ?? ''}:verify_asan_link_order=0`,
        },
        fill: () => fs.writeFileSync(trigger, ''),
        free: () => fs.rmSync(trigger),
      });
    } finally {
      fs.rmSync(trigger, { force: true });
    }
  });
});

describe('kill -9', () => {
  test('at 20 seeded random moments of runs and experiments: nothing finished is lost, running becomes interrupted, the database stays consistent', async () => {
    const random = seededRandom(18);
    const dataDir = makeDataDir();
    const finished = new Map();  // id -> {status, metrics, trace length} once seen finished
    const finishedExperiments = new Map();
    let kills = 0;
    const interrupted = new Set();
    for (let round = 0; round < 20; ++round) {
      const server = await startServer(dataDir, ['--no-access-log', '--max-runs', '4']);
      const { base } = server;
      // Nothing finished before is lost; nothing is left running by the previous process.
      const runs = (await getJson(`${base}/runs?limit=100`)).body.runs;
      for (const [id, seen] of finished) {
        const r = runs.find((x) => x.id === id);
        assert.ok(r, `run ${id} is still there`);
        assert.equal(r.status, seen.status);
        assert.deepEqual(r.metrics, seen.metrics);
        const trace = (await getJson(`${base}/runs/${id}/trace`)).body.samples.length;
        assert.equal(trace, seen.trace, `run ${id}: its trace`);
      }
      for (const r of runs) {
        if (r.status === 'interrupted' && r.stop_reason === 'server_restart') interrupted.add(r.id);
      }
      const experiments = (await getJson(`${base}/experiments?limit=100`)).body.experiments;
      for (const [id, status] of finishedExperiments) {
        assert.equal(experiments.find((x) => x.id === id)?.status, status, `experiment ${id}`);
      }
      // Work for this round: a run of a random length, one long enough to be running at the kill,
      // and every fourth round an experiment.
      const iterations = 1 + Math.floor(random() * 6);
      await postJson(`${base}/runs`, {
        scene: 'E1', params: { ...kSmall, max_iterations: iterations }, seed: round + 1,
      });
      await postJson(`${base}/runs`, { scene: 'E1', params: kLong, seed: 100 + round });
      if (round % 4 === 0) {
        const res = await postJson(`${base}/experiments`, {
          algorithms: ['exp_tau_rrt_star'], scenes: ['E1'], seeds: '1-6', budgets: [0, 0.1],
          explorable_samples: 20,
          params: kSmall,
        });
        assert.equal(res.status, 202, await res.text());
      }
      await sleep(Math.floor(random() * 1500));
      // What is finished now must survive the kill.
      for (const r of (await getJson(`${base}/runs?limit=100`)).body.runs) {
        if (!kTerminal.includes(r.status) || finished.has(r.id)) continue;
        const trace = (await getJson(`${base}/runs/${r.id}/trace`)).body.samples.length;
        finished.set(r.id, { status: r.status, metrics: r.metrics, trace });
      }
      for (const e of (await getJson(`${base}/experiments?limit=100`)).body.experiments) {
        if (kTerminal.includes(e.status)) finishedExperiments.set(e.id, e.status);
      }
      await server.stop('SIGKILL');
      kills += 1;
      assert.equal(integrityCheck(dataDir), 'ok', `round ${round}: integrity`);
    }
    const server = await startServer(dataDir, ['--no-access-log']);
    const runs = (await getJson(`${server.base}/runs?limit=100`)).body.runs;
    assert.ok(runs.every((r) => r.status !== 'running'), 'no run is running after a restart');
    // The experiments killed while queued or running resume and finish as if never killed.
    const experiments = await poll(
      async () => (await getJson(`${server.base}/experiments?limit=100`)).body.experiments,
      (list) => list.every((e) => kTerminal.includes(e.status)), 'every experiment finished', 120000);
    assert.equal(experiments.length, 5);
    for (const e of experiments) assert.equal(e.status, 'succeeded', JSON.stringify(e));
    await server.stop('SIGKILL');
    assert.equal(integrityCheck(dataDir), 'ok');
    assert.equal(kills, 20);
    assert.ok(finished.size > 0, 'some runs finished between the kills');
    assert.ok(interrupted.size > 0, 'some runs were killed while running');
    console.log(`kill -9: ${kills} kills, ${finished.size} finished runs kept, ` +
                `${interrupted.size} runs killed while running recorded interrupted, ` +
                `${experiments.length} experiments (${experiments.length - finishedExperiments.size} ` +
                'of them killed before their end) all succeeded after resuming');
  });
});

describe('connections', () => {
  test('2000 clients dripping bytes after a 413 are closed within the drain deadline; /health answers meanwhile', async () => {
    const server = await startServer(makeDataDir(), ['--no-access-log', '--drain-timeout', '2']);
    // 2000 unless this process may not open that many sockets (ctest raises the limit).
    const softLimit = Number(fs.readFileSync('/proc/self/limits', 'utf8')
      .match(/Max open files\s+(\d+)/)?.[1] ?? 1024);
    const count = Math.min(2000, softLimit - 200);
    if (count < 2000) console.log(`dripping: ${count} connections only (ulimit -n ${softLimit})`);
    const head = 'POST /api/v1/runs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n' +
                 'Content-Length: 100000000\r\n\r\n';
    const sockets = [];
    const closed = [];
    let refused = 0;
    const memoryBefore = memoryKb(server.child.pid);
    const started = Date.now();
    for (let i = 0; i < count; ++i) {
      await new Promise((resolve) => {
        // Half-open: the client goes on sending after the server's FIN, as a dripping client
        // would; only the server's drain deadline ends the connection.
        const s = net.connect({ port: server.port, host: '127.0.0.1', allowHalfOpen: true }, () => {
          s.write(head);
          resolve();
        });
        let seen = '';
        s.on('data', (d) => {
          const first = seen.length === 0;
          seen += d.toString('latin1');
          if (first && seen.startsWith('HTTP/1.1 413')) refused += 1;
        });
        s.on('error', () => {});
        s.on('close', () => closed.push(Date.now()));
        sockets.push(s);
      });
    }
    const drip = setInterval(() => {
      for (const s of sockets) if (!s.destroyed) s.write('x');
    }, 300);
    try {
      let answered = 0;
      for (let i = 0; i < 5; ++i) {
        const res = await fetch(`${server.base}/health`);
        assert.equal(res.status, 200);
        answered += 1;
        await sleep(200);
      }
      await poll(async () => closed.length, (n) => n === count, 'every dripping connection closed', 30000);
      const allClosedAfter = (Math.max(...closed) - started) / 1000;
      assert.equal(refused, count, 'each got its 413');
      assert.equal((await fetch(`${server.base}/health`)).status, 200);
      const memory = memoryKb(server.child.pid);
      console.log(`dripping: ${count} connections refused (413) and closed ${allClosedAfter.toFixed(1)} s ` +
                  `after the first was opened (--drain-timeout 2); /health answered ${answered} times meanwhile; ` +
                  `server RSS ${memoryBefore.rss} kB before, peak ${memory.peak} kB`);
    } finally {
      clearInterval(drip);
      for (const s of sockets) s.destroy();
      await server.stop('SIGKILL');
    }
  });

  test('connections over --max-connections get 503 too_many_connections; viewers over --max-viewers get 429', async () => {
    const dataDir = makeDataDir();
    const server = await startServer(dataDir, ['--no-access-log', '--max-connections', '8', '--max-viewers', '1']);
    // A run that goes on while the viewers come (the stream of an ended run may be closed by
    // the time the second viewer asks, which would free the first one's place).
    const run = await startRun(server.base, kLong, 1);
    await waitForRun(server.base, run.id, (r) => r.status === 'running', 'running');
    const target = `/api/v1/runs/${run.id}/stream`;
    const host = `127.0.0.1:${server.port}`;
    // One viewer holds its stream open; a second is refused.
    const viewer = net.connect(server.port, '127.0.0.1');
    await new Promise((resolve) => viewer.on('connect', resolve));
    viewer.write(upgradeRequest(target, host));
    await new Promise((resolve) => viewer.once('data', resolve));
    const second = await rawRequest(server.port, upgradeRequest(target, host));
    assert.equal(second.status, 429);
    assert.equal(JSON.parse(second.body).code, 'too_many_viewers');
    assert.equal((await postJson(`${server.base}/runs/${run.id}/cancel`, {})).status, 202);
    // Idle connections up to the cap (the viewer is closed first); the next one is answered 503
    // and closed.
    viewer.destroy();
    await sleep(500);
    const idle = [];
    while (idle.length < 8) {
      const s = net.connect(server.port, '127.0.0.1');
      await new Promise((resolve) => s.on('connect', resolve));
      s.on('error', () => {});
      idle.push(s);
    }
    await sleep(200);
    const over = await rawRequest(server.port, httpGet('/api/v1/health', host));
    assert.equal(over.status, 503);
    assert.equal(JSON.parse(over.body).code, 'too_many_connections');
    for (const s of idle) s.destroy();
    await poll(() => rawRequest(server.port, httpGet('/api/v1/health', host)),
               (r) => r.status === 200, '/health once connections closed', 10000);
    await server.stop('SIGKILL');
  });
});

describe('bad requests', () => {
  test('300 seed ranges of 100000 (a 5 KB body) get 422 with RSS growth under 20 MB', async () => {
    const server = await startServer(makeDataDir(), ['--no-access-log']);
    const seeds = Array.from({ length: 300 }, (_, i) => `${i * 100000}-${i * 100000 + 99999}`).join(',');
    const body = JSON.stringify({ algorithms: ['rf'], scenes: ['E1'], seeds });
    assert.ok(body.length < 6000);
    const before = memoryKb(server.child.pid);
    const res = await postJson(`${server.base}/experiments`, body);
    const problem = await res.json();
    assert.equal(res.status, 422);
    assert.equal(problem.code, 'too_many_experiment_runs');
    assert.equal(problem.errors[0].path, 'seeds');
    // Also as an array and with 3000 ranges (a 50 KB body).
    const many = Array.from({ length: 3000 }, (_, i) => `${i * 100000}-${i * 100000 + 99999}`).join(',');
    const res2 = await postJson(`${server.base}/experiments`, { algorithms: ['rf'], scenes: ['E1'], seeds: many });
    assert.equal(res2.status, 422);
    const after = memoryKb(server.child.pid);
    const growthMb = (after.peak - before.rss) / 1024;
    assert.ok(growthMb < 20, `RSS grew by ${growthMb.toFixed(1)} MB`);
    console.log(`seed ranges: 422 too_many_experiment_runs, peak RSS ${before.rss} kB -> ${after.peak} kB ` +
                `(+${growthMb.toFixed(1)} MB)`);
    await server.stop('SIGKILL');
  });

  test('a Host that is not allowed is refused on plain requests and on upgrades (DNS rebinding)', async () => {
    const server = await startServer(makeDataDir(), ['--no-access-log']);
    const { port } = server;
    for (const host of ['evil.test', `evil.test:${port}`, 'localhost.evil.test', '127.0.0.2']) {
      const r = await rawRequest(port, httpGet('/api/v1/health', host));
      assert.equal(r.status, 403, host);
      assert.equal(JSON.parse(r.body).code, 'host_not_allowed');
      const u = await rawRequest(port, upgradeRequest('/api/v1/runs/x/stream', host,
                                                      `Origin: http://${host}\r\n`));
      assert.equal(u.status, 403, `upgrade with Host ${host}`);
      const post = await rawRequest(port, `POST /api/v1/runs HTTP/1.1\r\nHost: ${host}\r\n` +
                                          'Content-Type: application/json\r\nContent-Length: 2\r\n\r\n{}');
      assert.equal(post.status, 403, `POST with Host ${host}`);
    }
    for (const host of [`127.0.0.1:${port}`, `localhost:${port}`, `[::1]:${port}`, 'LOCALHOST']) {
      assert.equal((await rawRequest(port, httpGet('/api/v1/health', host))).status, 200, host);
    }
    // Without a token, a POST a browser would send cross-site without asking is refused.
    const simple = await rawRequest(port, `POST /api/v1/runs/x/cancel HTTP/1.1\r\nHost: 127.0.0.1\r\n` +
                                          'Content-Type: text/plain\r\nContent-Length: 0\r\n\r\n');
    assert.equal(simple.status, 415);
    const bodiless = await rawRequest(port, `POST /api/v1/runs/x/cancel HTTP/1.1\r\nHost: 127.0.0.1\r\n` +
                                            'Content-Length: 0\r\n\r\n');
    assert.equal(bodiless.status, 415);
    const withHeader = await rawRequest(port, `POST /api/v1/runs/x/cancel HTTP/1.1\r\nHost: 127.0.0.1\r\n` +
                                              'X-Requested-With: tauex\r\nContent-Length: 0\r\n\r\n');
    assert.equal(withHeader.status, 404, 'past the check: no such run');
    await server.stop('SIGKILL');
  });

  test('every spelling of /plans reaches the plan pool and its limits', async () => {
    const server = await startServer(makeDataDir(), ['--no-access-log', '--max-plans', '1',
                                                      '--max-plan-iterations', '20000']);
    const { port } = server;
    const spellings = ['/api/v1/plans', '/api/v1/plans/', '/api/v1/%70lans', '//api//v1/plans',
                       '/api/v1/./plans', '/api/v1/x/../plans', '/api/v1/plans?x=1'];
    const post = (target, body) => rawRequest(port,
      `POST ${target} HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n` +
      `Content-Length: ${Buffer.byteLength(body)}\r\nConnection: close\r\n\r\n${body}`, { timeoutMs: 120000 });
    const over = JSON.stringify({ scene: 'four_spheres', iterations: 20001 });
    for (const target of spellings) {
      const r = await post(target, over);
      assert.equal(r.status, 422, target);
      assert.equal(JSON.parse(r.body).code, 'invalid_parameter', target);
    }
    // One long plan holds the single slot: every spelling gets 429 meanwhile.
    const long = post('/api/v1/plans', JSON.stringify({
      scene: 'four_spheres', planner: 'rrt_star', cost: 'ista', iterations: 4000, seed: 3 }));
    await sleep(300);
    let refused = 0;
    for (const target of spellings) {
      const r = await post(target, JSON.stringify({ scene: 'four_spheres', iterations: 10, seed: 1 }));
      if (r.status === 429) refused += 1;
      else assert.equal(r.status, 200, `${target}: ${r.body.slice(0, 200)}`);
      if (r.status === 429) assert.equal(JSON.parse(r.body).code, 'too_many_plans');
    }
    assert.equal((await long).status, 200);
    assert.equal(refused, spellings.length, 'each spelling was held to the limit of one plan');
    for (const target of spellings) {
      const r = await post(target, JSON.stringify({ scene: 'four_spheres', iterations: 10, seed: 1 }));
      assert.equal(r.status, 200, target);
      assert.ok('found' in JSON.parse(r.body));
    }
    await server.stop('SIGKILL');
  });

  test('a damaged stored stream gets a problem answer; the server and the run record live', async () => {
    const dataDir = makeDataDir();
    let server = await startServer(dataDir, ['--no-access-log']);
    const run = await startRun(server.base, kSmall, 1);
    await waitForRun(server.base, run.id, (r) => kTerminal.includes(r.status), 'the end');
    assert.equal(await server.stop(), 0);
    const runDir = path.join(dataDir, 'runs', run.id);
    for (const [file, damage] of [['stream_voxels.bin', 'not a voxel frame'], ['stream_state.json', '{"robot": [']]) {
      const original = fs.readFileSync(path.join(runDir, file));
      fs.writeFileSync(path.join(runDir, file), damage);
      server = await startServer(dataDir, ['--no-access-log']);
      const host = `127.0.0.1:${server.port}`;
      const r = await rawRequest(server.port, upgradeRequest(`/api/v1/runs/${run.id}/stream`, host));
      assert.equal(r.status, 500, file);
      assert.equal(JSON.parse(r.body).code, 'stream_unavailable', file);
      assert.equal((await fetch(`${server.base}/health`)).status, 200);
      assert.equal((await getJson(`${server.base}/runs/${run.id}`)).body.status, 'succeeded');
      assert.equal((await fetch(`${server.base}/runs/${run.id}/trace`)).status, 200);
      assert.equal(await server.stop(), 0);
      fs.writeFileSync(path.join(runDir, file), original);
    }
  });
});

describe('operation', () => {
  test('--token-file and TAUEX_TOKEN keep the token out of argv; mutating calls need it', async () => {
    const dataDir = makeDataDir();
    const tokenFile = path.join(dataDir, 'token');
    fs.writeFileSync(tokenFile, 'file-s3cret\n', { mode: 0o600 });
    for (const [args, env, token] of [[['--token-file', tokenFile], undefined, 'file-s3cret'],
                                      [[], { TAUEX_TOKEN: 'env-s3cret' }, 'env-s3cret']]) {
      const server = await startServer(dataDir, ['--no-access-log', ...args], { env });
      try {
        const argv = fs.readFileSync(`/proc/${server.child.pid}/cmdline`, 'latin1');
        assert.ok(!argv.includes(token), `the token is not in argv: ${argv.split('\0').join(' ')}`);
        assert.equal((await (await fetch(`${server.base}/health`)).json()).auth, 'token');
        const run = { scene: 'E1', params: kSmall, seed: 1 };
        assert.equal((await postJson(`${server.base}/runs`, run)).status, 401);
        const ok = await fetch(`${server.base}/runs`, {
          method: 'POST', body: JSON.stringify(run),
          headers: { 'content-type': 'application/json', authorization: `Bearer ${token}` },
        });
        assert.equal(ok.status, 202, JSON.stringify(await ok.json()));
      } finally {
        await server.stop('SIGKILL');
      }
    }
  });

  test('body limits per route are applied to Content-Length before the body is read, on every spelling', async () => {
    const server = await startServer(makeDataDir(), ['--no-access-log', '--max-body', '1000',
                                                     '--max-scene-body', '100000']);
    const { port } = server;
    const head = (target, length) => `POST ${target} HTTP/1.1\r\nHost: 127.0.0.1\r\n` +
      `Content-Type: application/json\r\nContent-Length: ${length}\r\n\r\n`;
    // Over the route's limit: 413 at once, though no byte of the body was sent.
    for (const [target, length, limit] of [['/api/v1/runs', 5000, '--max-body'],
                                           ['/api/v1/experiments', 1001, '--max-body'],
                                           ['/api/v1/scenes', 100001, '--max-scene-body'],
                                           ['//api/v1/%73cenes/', 100001, '--max-scene-body'],
                                           ['/api/v1/robots', 200000, '--max-scene-body']]) {
      const r = await rawRequest(port, head(target, length));
      assert.equal(r.status, 413, `${target} with Content-Length ${length}`);
      assert.equal(JSON.parse(r.body).code, 'payload_too_large');
      assert.match(JSON.parse(r.body).detail, new RegExp(limit), target);
    }
    // A scene upload over --max-body but within --max-scene-body is read and judged on its content.
    const body = `{"id": "big"${' '.repeat(4980)}}`;
    for (const target of ['/api/v1/scenes', '//api/v1/%73cenes/']) {
      const r = await rawRequest(port, head(target, Buffer.byteLength(body)) + body);
      assert.ok(r.status >= 400 && r.status < 500 && r.status !== 413, `${target}: ${r.status} ${r.body}`);
    }
    await server.stop('SIGKILL');
  });

  test('out of descriptors the accept loop backs off instead of spinning, and accepts again once some close', async () => {
    const server = await startServer(makeDataDir(), ['--no-access-log', '--idle-timeout', '60']);
    const { pid } = server.child;
    const open = fs.readdirSync(`/proc/${pid}/fd`).length;
    const limit = open + 16;
    execFileSync('prlimit', ['--pid', String(pid), `--nofile=${limit}:${limit}`]);
    // More idle connections than the server has descriptors left: the rest wait in the backlog.
    const sockets = await Promise.all(Array.from({ length: 40 }, () => new Promise((resolve) => {
      const s = net.connect(server.port, '127.0.0.1', () => resolve(s));
      s.on('error', () => {});
    })));
    await sleep(300);
    assert.ok(fs.readdirSync(`/proc/${pid}/fd`).length >= limit - 1, 'the server is out of descriptors');
    const cpuTicks = () => {
      const fields = fs.readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
      return Number(fields[11]) + Number(fields[12]);  // utime + stime
    };
    const ticksPerSecond = 100;
    const before = cpuTicks();
    await sleep(2000);
    const used = (cpuTicks() - before) / ticksPerSecond;
    // A loop that retried accept at once would take a whole CPU for the 2 s.
    assert.ok(used < 0.5, `the server used ${used} s of CPU in 2 s while out of descriptors`);
    const health = fetch(`${server.base}/health`);
    await sleep(200);
    for (const s of sockets) s.destroy();
    assert.equal((await health).status, 200, '/health is answered once descriptors are free');
    console.log(`EMFILE: ${sockets.length} connections against ${limit - open} free descriptors; ` +
                `${used.toFixed(2)} s CPU in 2 s while out of them; /health answered after`);
    await server.stop('SIGKILL');
  });
});
