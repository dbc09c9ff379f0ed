#!/usr/bin/env bash
# Server load benchmark (issue 7), loopback only, bounded in time. Prints one JSON object.
#
#   tests/bench/load.sh [TAUEX_BINARY]        default: build/server-release/bin/tauex
#
# 1. The baseline: one E1 exploration with the defaults (seed 1) from `tauex run --threads 1`
#    (the server scores each run's tree on one thread, so this is the same run).
# 2. `tauex serve --port 0` with a temp data dir; the same run through POST /api/v1/runs.
#    While it runs: VIEWERS WebSocket viewers of its stream (tests/bench/load_viewers.mjs,
#    from the start to `finished`) and, once it is running, `wrk` with CONNECTIONS connections
#    against GET /api/v1/runs/{id} for WRK_SECONDS (tests/bench/load_wrk.lua).
# 3. The run's own speed (steps per wall second) against the baseline.
#
# CPU placement (PIN=1, the default, on a machine with at least 2 CPUs this process may use):
# the server gets `--run-cpus FIRST --io-cpus REST`, so its runs have the first CPU and its
# I/O and request threads the others; the load generators (wrk, the viewers) run on REST too,
# as clients elsewhere would not take the run's CPU; the CLI baseline runs on FIRST, so both
# runs have the same CPU. PIN=0: no placement, everything shares every CPU.
#
# Environment: VIEWERS (20), CONNECTIONS (64), WRK_THREADS (2), WRK_SECONDS (20),
# RUN_TIMEOUT_S (600), PIN (1), SKIP_CLI=1 to skip the baseline, SCENARIO (a run request; default: E1,
# exp_tau_rrt_star, seed 1, everything else default).
# Reach (issue 7): p99 <= 10 ms, no viewer lags more than 250 ms, run speed within 10 % of the
# CLI's.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
tauex=${1:-$root/build/server-release/bin/tauex}
viewers=${VIEWERS:-20}
connections=${CONNECTIONS:-64}
wrk_threads=${WRK_THREADS:-2}
wrk_seconds=${WRK_SECONDS:-20}
run_timeout=${RUN_TIMEOUT_S:-600}
pin=${PIN:-1}

die() { echo "load.sh: $*" >&2; exit 1; }
[ -x "$tauex" ] || die "no tauex binary at $tauex (build it: cmake --build build/server-release --target tauex)"
command -v wrk >/dev/null || die "wrk is not installed (bash setup.sh deps)"
command -v node >/dev/null || die "node is not installed (bash setup.sh deps)"
command -v curl >/dev/null || die "curl is not installed"
[ -d "$root/tests/contract/node_modules/ws" ] || die "run 'npm ci' in tests/contract (the ws package)"

tmp=$(mktemp -d /tmp/tauex-load.XXXXXX)
server_pid=""
cleanup() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -INT "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT

# CPU placement: the first allowed CPU for runs, the rest for I/O and the load generators.
run_cpus="" io_cpus=""
on_run_cpus=() on_io_cpus=() serve_cpus=()
if [ "$pin" = 1 ] && command -v taskset >/dev/null; then
  mapfile -t cpus < <(python3 -c "import os; print('\n'.join(map(str, sorted(os.sched_getaffinity(0)))))")
  if [ "${#cpus[@]}" -ge 2 ]; then
    run_cpus=${cpus[0]}
    io_cpus=$(IFS=,; echo "${cpus[*]:1}")
    on_run_cpus=(taskset -c "$run_cpus")
    on_io_cpus=(taskset -c "$io_cpus")
    serve_cpus=(--run-cpus "$run_cpus" --io-cpus "$io_cpus")
  fi
fi

scenario=${SCENARIO:-'{"kind": "exploration", "scene": "E1", "algorithm": "exp_tau_rrt_star", "seed": 1}'}
json_field() { node -e "const j=JSON.parse(require('fs').readFileSync(0,'utf8'));const v=$1;process.stdout.write(v===undefined||v===null?'':String(v))"; }

# 1. Baseline from the CLI.
cli_json=null
if [ "${SKIP_CLI:-0}" != 1 ]; then
  echo "$scenario" > "$tmp/e1.json"
  echo "load.sh: baseline: tauex run e1.json --threads 1" >&2
  timeout "$run_timeout" "${on_run_cpus[@]}" "$tauex" run "$tmp/e1.json" --out "$tmp/cli" --threads 1 --quiet >/dev/null
  cli_json=$(node -e "const s=JSON.parse(require('fs').readFileSync('$tmp/cli/summary.json','utf8'));
    console.log(JSON.stringify({stop_reason: s.stop_reason, steps: s.steps, energy: s.energy,
      wall_time_s: s.wall_time_s, steps_per_s: s.steps / s.wall_time_s}))")
fi

# 2. The server and the same run through the API.
"$tauex" serve --port 0 --data-dir "$tmp/data" --max-runs 2 "${serve_cpus[@]}" >"$tmp/serve.log" 2>&1 &
server_pid=$!
port=""
for _ in $(seq 1 100); do
  port=$(sed -n 's|.*listening on http://127\.0\.0\.1:\([0-9]*\)/.*|\1|p' "$tmp/serve.log")
  [ -n "$port" ] && break
  kill -0 "$server_pid" 2>/dev/null || die "tauex serve exited: $(cat "$tmp/serve.log")"
  sleep 0.1
done
[ -n "$port" ] || die "tauex serve did not print its port"
base="http://127.0.0.1:$port"
echo "load.sh: server on $base" >&2

created=$(curl -sf -X POST "$base/api/v1/runs" -H 'content-type: application/json' -d "$scenario")
run_id=$(echo "$created" | json_field 'j.id')
[ -n "$run_id" ] || die "POST /runs failed: $created"
echo "load.sh: run $run_id" >&2

"${on_io_cpus[@]}" node "$here/load_viewers.mjs" "$base" "$run_id" "$viewers" "$run_timeout" >"$tmp/viewers.json" &
viewers_pid=$!

status=""
for _ in $(seq 1 600); do
  status=$(curl -sf "$base/api/v1/runs/$run_id" | json_field 'j.status')
  [ "$status" = running ] && break
  [ "$status" = queued ] || die "run is $status before it ran"
  sleep 0.1
done
[ "$status" = running ] || die "run did not start"

echo "load.sh: wrk -t$wrk_threads -c$connections -d${wrk_seconds}s GET /api/v1/runs/$run_id" >&2
"${on_io_cpus[@]}" wrk -t"$wrk_threads" -c"$connections" -d"${wrk_seconds}s" --timeout 5s \
  -s "$here/load_wrk.lua" "$base/api/v1/runs/$run_id" >"$tmp/wrk.out" 2>&1 ||
  die "wrk failed: $(cat "$tmp/wrk.out")"
wrk_json=$(grep '^{' "$tmp/wrk.out" | tail -n 1)
status_after_wrk=$(curl -sf "$base/api/v1/runs/$run_id" | json_field 'j.status')

wait "$viewers_pid" || die "viewers failed"
for _ in $(seq 1 "$run_timeout"); do
  status=$(curl -sf "$base/api/v1/runs/$run_id" | json_field 'j.status')
  case "$status" in queued | running) sleep 1 ;; *) break ;; esac
done
run=$(curl -sf "$base/api/v1/runs/$run_id")
server_json=$(echo "$run" | node -e "const r=JSON.parse(require('fs').readFileSync(0,'utf8'));
  const m=r.metrics; console.log(JSON.stringify({status: r.status, stop_reason: r.stop_reason,
    steps: m.steps, energy: m.energy, wall_time_s: m.wall_time_s,
    steps_per_s: m.steps / m.wall_time_s}))")
kill -INT "$server_pid"
wait "$server_pid" || true
server_pid=""

# 3. Everything as one JSON object, with the reach of issue 7.
node -e "
const wrk = $wrk_json, viewers = $(cat "$tmp/viewers.json"), server = $server_json, cli = $cli_json;
const out = {
  machine: {cores: require('os').cpus().length, load_average_1m: require('os').loadavg()[0]},
  cpus: {run: '$run_cpus' || 'any', io_and_load_generators: '$io_cpus' || 'any'},
  scenario: $scenario,
  wrk: Object.assign({connections: $connections, threads: $wrk_threads,
                      run_status_after: '$status_after_wrk'}, wrk),
  viewers, server_run: server, cli_run: cli,
};
out.reach = {
  p99_le_10ms: wrk.latency_ms.p99 <= 10,
  viewer_lag_le_250ms: viewers.every_viewer_every_event_in_order &&
                       viewers.lag_vs_first_viewer_ms.max <= 250,
};
if (cli) {
  out.run_speed_vs_cli = server.steps_per_s / cli.steps_per_s;
  out.same_run_as_cli = server.steps === cli.steps && Math.abs(server.energy - cli.energy) <= 1e-6 * Math.abs(cli.energy);
  out.reach.run_speed_within_10pct = out.run_speed_vs_cli >= 0.9;
}
console.log(JSON.stringify(out, null, 2));
"
