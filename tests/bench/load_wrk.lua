-- wrk script for tests/bench/load.sh: counts non-200 answers and prints the summary as one
-- JSON line (latencies in milliseconds from wrk's own latency distribution).
local threads = {}

function setup(thread)
  table.insert(threads, thread)
end

function init(args)
  non200 = 0
end

function response(status, headers, body)
  if status ~= 200 then
    non200 = non200 + 1
  end
end

function done(summary, latency, requests)
  local non200_total = 0
  for _, t in ipairs(threads) do
    non200_total = non200_total + t:get("non200")
  end
  local seconds = summary.duration / 1e6
  local errors = summary.errors.connect + summary.errors.read + summary.errors.write +
                 summary.errors.timeout
  io.write(string.format(
    '{"requests": %d, "duration_s": %.3f, "requests_per_s": %.1f, "non_200": %d, ' ..
    '"socket_errors": %d, "latency_ms": {"mean": %.3f, "p50": %.3f, "p90": %.3f, ' ..
    '"p99": %.3f, "max": %.3f}}\n',
    summary.requests, seconds, summary.requests / seconds, non200_total, errors,
    latency.mean / 1000, latency:percentile(50) / 1000, latency:percentile(90) / 1000,
    latency:percentile(99) / 1000, latency.max / 1000))
end
