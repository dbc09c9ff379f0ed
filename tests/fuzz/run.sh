#!/usr/bin/env bash
# Builds the fuzz targets (preset `fuzz`), writes their seed corpora and runs each one for a
# bounded time. Crashes go to build/fuzz/artifacts/<target>/; the corpora grow in
# build/fuzz/corpus/<target>/ and are reused by the next run.
#
#   tests/fuzz/run.sh [SECONDS] [TARGET ...]     default: 300 s each, fuzz_scenario fuzz_http
#   RUNS=1000000 tests/fuzz/run.sh 0 fuzz_http   a number of executions instead (0 s: no time limit)
#   TIMEOUT=S: seconds one input may take before it counts as a hang (default 60)
#
# Reproduce a crash: build/fuzz/bin/fuzz_http build/fuzz/artifacts/fuzz_http/crash-<sha1>
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=${1:-300}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scenario fuzz_http)
build=$root/build/fuzz

cd "$root"
if [ "${SKIP_BUILD:-0}" != 1 ]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz --target "${targets[@]}"
fi

# Seeds: every robot, scene and example document, a few run requests; for the HTTP target
# one raw request per route, and the documents as POST bodies.
seed_scenario() {
  local dir=$build/corpus/fuzz_scenario
  mkdir -p "$dir"
  cp api/examples/valid/*.json api/examples/invalid/*.json scenes/*.json scenes/robots/*.json "$dir"/
  local i=0
  for r in '{"scene": "E1"}' \
    '{"kind": "exploration", "robot": "arm6", "scene": "E2", "algorithm": "exp_d_rrt_star", "params": {"K": 500}, "budget": {"energy_max": 100, "time_max": 30}, "seed": 7, "label": "x"}' \
    '{"kind": "coverage", "scene": "four_spheres", "algorithm": "cover_optimal"}' \
    '{"kind": "coverage", "scene": "E1", "algorithm": "cover_rrt", "params": {"cost": "ista"}}' \
    '{"scene": "E3", "algorithm": "exp_tau_rrt_star_v", "budget": {"energy_max": 0}}'; do
    printf '%s' "$r" >"$dir/run_$i.json"
    i=$((i + 1))
  done
}

request() {  # request FILE METHOD TARGET [BODY_FILE] [EXTRA_HEADERS]
  local file=$1 method=$2 target=$3 body=${4:-} extra=${5:-}
  {
    printf '%s %s HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n%b' "$method" "$target" "$extra"
    if [ -n "$body" ]; then
      printf 'Content-Type: application/json\r\nContent-Length: %d\r\n\r\n' "$(wc -c <"$body")"
      cat "$body"
    else
      printf '\r\n'
    fi
  } >"$file"
}

seed_http() {
  local dir=$build/corpus/fuzz_http
  mkdir -p "$dir"
  local t i=0
  for t in /api/v1/health /api/v1/openapi.yaml /api/v1/robots /api/v1/robots/arm6 \
    /api/v1/scenes /api/v1/scenes/E1 /api/v1/algorithms '/api/v1/runs?limit=5&status=succeeded' \
    '/api/v1/runs?cursor=3' /api/v1/runs/0123456789abcdef /api/v1/runs/0123456789abcdef/trace \
    '/api/v1/runs/0123456789abcdef/trace?format=csv' /api/v1/runs/0123456789abcdef/trajectory \
    '/api/v1/runs/0123456789abcdef/map?format=voxels' /api/v1/runs/0123456789abcdef/stream \
    / /index.html '/assets/%2e%2e/x' /api/v2/x; do
    request "$dir/get_$i.http" GET "$t"
    i=$((i + 1))
  done
  request "$dir/head_0.http" HEAD /api/v1/health
  request "$dir/delete_0.http" DELETE /api/v1/runs/0123456789abcdef
  request "$dir/cancel_0.http" POST /api/v1/runs/0123456789abcdef/cancel
  request "$dir/put_0.http" PUT /api/v1/runs
  request "$dir/upgrade_0.http" GET /api/v1/runs/0123456789abcdef/stream "" \
    'Connection: Upgrade\r\nUpgrade: websocket\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Protocol: bearer, fuzz-token\r\nOrigin: http://127.0.0.1:8080\r\n'
  request "$dir/auth_0.http" GET /api/v1/health "" 'Authorization: Bearer fuzz-token\r\n'
  local body=$build/corpus/.body.json
  i=0
  for r in '{"scene": "E1", "params": {"K": 300, "max_iterations": 1}}' \
    '{"kind": "coverage", "scene": "four_spheres", "algorithm": "cover_rrt", "params": {"K": 100}}' \
    '{"scene": "E1", "budget": {"energy_max": -1}}' '{"scene": "nowhere"}' '[1, 2]'; do
    printf '%s' "$r" >"$body"
    request "$dir/post_run_$i.http" POST /api/v1/runs "$body"
    i=$((i + 1))
  done
  for f in api/examples/valid/*.json api/examples/invalid/scene_*.json; do
    request "$dir/post_scene_$(basename "$f" .json).http" POST /api/v1/scenes "$f"
  done
  rm -f "$body"
}

seed_scenario
seed_http

status=0
for target in "${targets[@]}"; do
  case "$target" in
    fuzz_scenario) dict=$here/scenario.dict ;;
    fuzz_http) dict=$here/http.dict ;;
    *) echo "run.sh: unknown target $target" >&2; exit 2 ;;
  esac
  mkdir -p "$build/artifacts/$target"
  echo "run.sh: $target for ${seconds}s${RUNS:+ or $RUNS executions}" >&2
  limits=(-max_total_time="$seconds")
  [ -z "${RUNS:-}" ] || limits+=(-runs="$RUNS")
  "$build/bin/$target" "$build/corpus/$target" -dict="$dict" "${limits[@]}" \
    -timeout="${TIMEOUT:-60}" -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$target/" || status=1
done
exit $status
