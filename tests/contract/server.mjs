// Starts the real `tauex serve` on a free port with a temporary data directory.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const sourceDir = process.env.TAUEX_SOURCE_DIR ?? path.resolve(import.meta.dirname, '../..');
export const tauexBin = process.env.TAUEX_BIN ?? path.join(sourceDir, 'build/ci/bin/tauex');

export function makeDataDir() {
  return fs.mkdtempSync(path.join(os.tmpdir(), 'tauex-contract-'));
}

/** Starts the server; resolves to {base, port, child, stop()} once it prints its URL. */
// Every server started here, so a failed test cannot leave one running (which would keep the test
// process alive until its timeout).
const liveServers = new Set();

/** Kills every server this module started that is still running. */
export function stopAllServers() {
  for (const child of liveServers) child.kill('SIGKILL');
  liveServers.clear();
}

/** `env`: variables added to this process's environment for the server. */
export function startServer(dataDir, extraArgs = [], { env } = {}) {
  const args = ['serve', '--port', '0', '--data-dir', dataDir, '--web-dir',
                path.join(dataDir, 'no-web'), ...extraArgs];
  const child = spawn(tauexBin, args, {
    stdio: ['ignore', 'pipe', 'pipe'], env: env ? { ...process.env, ...env } : process.env,
  });
  liveServers.add(child);
  child.once('exit', () => liveServers.delete(child));
  let output = '';
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      child.kill('SIGKILL');
      reject(new Error(`tauex serve did not start:\n${output}`));
    }, 30000);
    const onData = (chunk) => {
      output += chunk.toString();
      const m = output.match(/listening on (http:\/\/[0-9.]+:(\d+))\//);
      if (!m) return;
      clearTimeout(timer);
      resolve({
        base: `${m[1]}/api/v1`,
        port: Number(m[2]),
        child,
        output: () => output,
        stop: (signal = 'SIGTERM') => new Promise((done) => {
          if (child.exitCode !== null || child.signalCode !== null) return done(child.exitCode);
          child.once('exit', (code) => done(code));
          child.kill(signal);
        }),
      });
    };
    child.stdout.on('data', onData);
    child.stderr.on('data', (c) => { output += c.toString(); });
    child.once('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`tauex serve exited with ${code}:\n${output}`));
    });
  });
}
