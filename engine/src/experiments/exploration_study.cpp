#include "tauex/experiments/exploration_study.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <queue>
#include <set>
#include <sstream>
#include <tuple>

#include "tauex/core/error.hpp"
#include "tauex/experiments/protocols.hpp"
#include "tauex/robot/holding_torque.hpp"
#include "tauex/runs/run.hpp"

namespace tauex::experiments {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> splitOn(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

double parseReal(const std::string& item, const std::string& where) {
  const std::string s = trimmed(item);
  char* end = nullptr;
  const double v = s.empty() ? 0.0 : std::strtod(s.c_str(), &end);
  TAUEX_CHECK(!s.empty() && end == s.c_str() + s.size() && std::isfinite(v),
              ErrorCode::kInvalidArgument, where, "'" + item + "' is not a finite number");
  return v;
}

std::uint64_t parseSeed(const std::string& item, const std::string& where) {
  const std::string s = trimmed(item);
  const bool digits = !s.empty() && s.size() <= 19 && std::all_of(s.begin(), s.end(), [](char c) {
    return c >= '0' && c <= '9';
  });
  TAUEX_CHECK(digits, ErrorCode::kInvalidArgument, where,
              "'" + item + "' is not a non-negative integer seed");
  return std::stoull(s);
}

}  // namespace

void writeFileAtomically(const std::string& file, const std::string& text) {
  const fs::path path(file);
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  TAUEX_CHECK(!ec, ErrorCode::kIoError, path.parent_path().string(),
              "cannot create directory: " + ec.message());
  // Unique to this process and call: shards sharing a directory may write the same file.
  static std::atomic<unsigned long> counter{0};
  const fs::path tmp =
      path.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(++counter);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    TAUEX_CHECK(static_cast<bool>(out), ErrorCode::kIoError, tmp.string(), "cannot write");
    out << text;
    out.flush();
    TAUEX_CHECK(static_cast<bool>(out), ErrorCode::kIoError, tmp.string(), "write failed");
  }
  fs::rename(tmp, path, ec);
  TAUEX_CHECK(!ec, ErrorCode::kIoError, path.string(), "cannot rename into place: " + ec.message());
}

namespace {

std::string traceText(const StudyRunTrace& t) {
  std::ostringstream os;
  os.precision(17);  // 17 significant digits: reading the text back gives the same double
  os << "# tauex exploration study run\n"
     << "# algorithm," << t.key.algorithm << "\n"
     << "# scene," << t.key.scene << "\n"
     << "# seed," << t.key.seed << "\n"
     << "# config," << t.config << "\n"
     << "# stop_reason," << t.stop_reason << "\n"
     << "# steps," << t.steps << "\n"
     << "# energy," << t.energy << "\n"
     << "# energy_max," << t.energy_max << "\n"
     << "# time_s," << t.time_s << "\n"
     << "# explored," << t.explored << "\n"
     << "# wall_time_s," << t.wall_time_s << "\n";
  if (t.scans) os << "# scans," << *t.scans << "\n";
  if (t.max_torque_ratio) os << "# max_torque_ratio," << *t.max_torque_ratio << "\n";
  for (const auto& [name, value] : t.metrics) {
    os << "# metric." << name << ',' << value << "\n";
  }
  os << "energy,explored,t,step\n";
  for (const auto& p : t.points) {
    os << p.energy << ',' << p.explored << ',' << p.t << ',' << p.step << '\n';
  }
  return os.str();
}

/// Collects the sensings of one run into its trace.
struct TraceSink final : EventSink {
  explicit TraceSink(StudyRunTrace& t) : trace(t) {}
  void onEvent(const Event& event) override {
    if (const auto* s = std::get_if<ScanApplied>(&event)) {
      trace.points.push_back({s->energy, s->volumes.explored, s->t, s->step});
    }
  }
  StudyRunTrace& trace;
};

// The value of `key` among the "key,value" fields read from the file at `path`.
const std::string& fieldOf(const std::map<std::string, std::string>& fields, const std::string& key,
                           const std::string& path) {
  const auto it = fields.find(key);
  TAUEX_CHECK(it != fields.end(), ErrorCode::kParseError, path, "'" + key + "' is missing");
  return it->second;
}

// The [lo, hi] ranges of a seed list, each item checked.
std::vector<std::pair<std::uint64_t, std::uint64_t>> seedRanges(const std::string& text,
                                                                const std::string& where) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges;
  for (const std::string& item : splitOn(text, ',')) {
    const auto dash = item.find('-');
    std::uint64_t lo = 0, hi = 0;
    if (dash == std::string::npos) {
      lo = hi = parseSeed(item, where);
    } else {
      lo = parseSeed(item.substr(0, dash), where);
      hi = parseSeed(item.substr(dash + 1), where);
      TAUEX_CHECK(lo <= hi, ErrorCode::kInvalidArgument, where,
                  "range '" + item + "' runs backwards");
      TAUEX_CHECK(hi - lo < 100000, ErrorCode::kInvalidArgument, where,
                  "range '" + item + "' has more than 100000 seeds");
    }
    ranges.emplace_back(lo, hi);
  }
  return ranges;
}

// The canonical text of a request (robot, scene, algorithm, seed, budgets, every parameter with
// 17 significant digits) that a run file records.
std::string requestFingerprint(const RunRequest& r) {
  std::ostringstream os;
  os.precision(17);
  os << "robot=" << r.robot << ";scene=" << r.scene << ";algorithm=" << r.algorithm
     << ";seed=" << r.seed << ";energy_max=" << r.budget.energy_max
     << ";time_max=" << r.budget.time_max;
  for (const auto& spec : r.params.specs()) {
    os << ';' << spec.name << '=';
    switch (spec.type) {
      case ParamType::kString: os << r.params.getString(spec.name); break;
      case ParamType::kBool: os << (r.params.getBool(spec.name) ? "true" : "false"); break;
      default: os << r.params.getDouble(spec.name);
    }
  }
  return os.str();
}

}  // namespace

bool ExplorationStudyDefinition::operator==(const ExplorationStudyDefinition& o) const {
  return algorithms == o.algorithms && scenes == o.scenes && seeds == o.seeds &&
         budgets == o.budgets && energy_unit == o.energy_unit && params == o.params &&
         robot == o.robot && explorable_samples == o.explorable_samples;
}

std::vector<std::string> studyAlgorithms(const std::vector<AlgorithmInfo>& available) {
  static const std::vector<std::string> kTable51 = {"exp_tau_rrt_star",
                                                    "exp_tau_rrt",
                                                    "exp_d_rrt_star",
                                                    "exp_tau_rrt_star_v",
                                                    "rf",
                                                    "mer_cspace",
                                                    "set",
                                                    "cov"};
  std::vector<std::string> out;
  for (const auto& name : kTable51) {
    const bool known = std::any_of(available.begin(), available.end(), [&](const AlgorithmInfo& a) {
      return a.name == name && a.kind == "exploration";
    });
    if (known) out.push_back(name);
  }
  return out;
}

std::uint64_t countSeedList(const std::string& text, const std::string& where) {
  std::uint64_t count = 0;
  for (const auto& [lo, hi] : seedRanges(text, where)) count += hi - lo + 1;
  return count;
}

std::vector<std::uint64_t> parseSeedList(const std::string& text, const std::string& where) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (const auto& [lo, hi] : seedRanges(text, where)) {
    for (std::uint64_t s = lo;; ++s) {
      TAUEX_CHECK(seen.insert(s).second, ErrorCode::kInvalidArgument, where,
                  "seed " + std::to_string(s) + " is given twice");
      seeds.push_back(s);
      if (s == hi) break;
    }
  }
  TAUEX_CHECK(!seeds.empty(), ErrorCode::kInvalidArgument, where, "needs at least one seed");
  return seeds;
}

std::vector<double> parseBudgetList(const std::string& text, const std::string& where) {
  std::vector<double> budgets;
  if (text.find(':') != std::string::npos) {
    const std::vector<std::string> parts = splitOn(text, ':');
    TAUEX_CHECK(parts.size() == 3, ErrorCode::kInvalidArgument, where,
                "'" + text + "' is not START:STOP:STEP");
    const double start = parseReal(parts[0], where), stop = parseReal(parts[1], where),
                 step = parseReal(parts[2], where);
    TAUEX_CHECK(start >= 0, ErrorCode::kInvalidArgument, where, "budgets must be >= 0");
    TAUEX_CHECK(step > 0, ErrorCode::kInvalidArgument, where, "STEP must be positive");
    TAUEX_CHECK(stop >= start, ErrorCode::kInvalidArgument, where, "STOP is below START");
    const double count = std::floor((stop - start) / step + 1e-9) + 1;
    TAUEX_CHECK(count <= 10000, ErrorCode::kInvalidArgument, where,
                "more than 10000 budgets in the grid");
    for (long i = 0; i < static_cast<long>(count); ++i) {
      // Grid points by multiplication, not accumulation, so "0:10:0.1" ends at 10 exactly.
      const double v = start + step * static_cast<double>(i);
      budgets.push_back(std::abs(v - stop) < 1e-9 * std::max(1.0, stop) ? stop : v);
    }
    return budgets;
  }
  for (const std::string& item : splitOn(text, ',')) {
    const double v = parseReal(item, where);
    TAUEX_CHECK(v >= 0, ErrorCode::kInvalidArgument, where, "budgets must be >= 0");
    TAUEX_CHECK(budgets.empty() || v > budgets.back(), ErrorCode::kInvalidArgument, where,
                "budgets must be strictly increasing");
    budgets.push_back(v);
  }
  TAUEX_CHECK(!budgets.empty(), ErrorCode::kInvalidArgument, where, "needs at least one budget");
  return budgets;
}

StudyShard parseShard(const std::string& text, const std::string& where) {
  const auto slash = text.find('/');
  TAUEX_CHECK(slash != std::string::npos, ErrorCode::kInvalidArgument, where,
              "'" + text + "' is not I/N");
  const std::uint64_t i = parseSeed(text.substr(0, slash), where);
  const std::uint64_t n = parseSeed(text.substr(slash + 1), where);
  TAUEX_CHECK(n >= 1 && n <= 100000, ErrorCode::kInvalidArgument, where,
              "N must be in [1, 100000]");
  TAUEX_CHECK(i < n, ErrorCode::kInvalidArgument, where, "I must be in [0, N)");
  return {static_cast<int>(i), static_cast<int>(n)};
}

std::vector<std::pair<std::string, double>> parseParamOverrides(const std::string& text,
                                                                const std::string& where) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& item : splitOn(text, ',')) {
    const auto eq = item.find('=');
    TAUEX_CHECK(eq != std::string::npos && eq > 0, ErrorCode::kInvalidArgument, where,
                "'" + item + "' is not name=value");
    const std::string name = trimmed(item.substr(0, eq));
    for (const auto& p : out) {
      TAUEX_CHECK(p.first != name, ErrorCode::kInvalidArgument, where,
                  "parameter '" + name + "' is given twice");
    }
    out.emplace_back(name, parseReal(item.substr(eq + 1), where + " " + name));
  }
  return out;
}

void validateStudy(const ExplorationStudyDefinition& d,
                   const std::vector<AlgorithmInfo>& available) {
  TAUEX_CHECK(!d.algorithms.empty(), ErrorCode::kInvalidArgument, "algorithms",
              "needs at least one algorithm");
  std::set<std::string> names;
  for (const auto& a : d.algorithms) {
    findAlgorithm(available, a, "exploration");
    TAUEX_CHECK(names.insert(a).second, ErrorCode::kInvalidArgument, "algorithms",
                "'" + a + "' is given twice");
  }
  TAUEX_CHECK(!d.scenes.empty(), ErrorCode::kInvalidArgument, "scenes", "needs at least one scene");
  std::set<std::string> scenes(d.scenes.begin(), d.scenes.end());
  TAUEX_CHECK(scenes.size() == d.scenes.size(), ErrorCode::kInvalidArgument, "scenes",
              "a scene is given twice");
  for (const auto& s : d.scenes) {
    const bool plain = !s.empty() && s.find('/') == std::string::npos && s != "." && s != "..";
    TAUEX_CHECK(plain, ErrorCode::kInvalidArgument, "scenes", "'" + s + "' is not a scene name");
  }
  TAUEX_CHECK(!d.seeds.empty(), ErrorCode::kInvalidArgument, "seeds", "needs at least one seed");
  std::set<std::uint64_t> seeds(d.seeds.begin(), d.seeds.end());
  TAUEX_CHECK(seeds.size() == d.seeds.size(), ErrorCode::kInvalidArgument, "seeds",
              "a seed is given twice");
  TAUEX_CHECK(!d.budgets.empty(), ErrorCode::kInvalidArgument, "budgets",
              "needs at least one budget");
  for (std::size_t i = 0; i < d.budgets.size(); ++i) {
    TAUEX_CHECK(std::isfinite(d.budgets[i]) && d.budgets[i] >= 0, ErrorCode::kInvalidArgument,
                "budgets", "budgets must be finite and >= 0");
    TAUEX_CHECK(i == 0 || d.budgets[i] > d.budgets[i - 1], ErrorCode::kInvalidArgument, "budgets",
                "budgets must be strictly increasing");
  }
  TAUEX_CHECK(std::isfinite(d.energy_unit) && d.energy_unit > 0, ErrorCode::kInvalidArgument,
              "energy_unit", "must be a positive number of N²·m²·s");
  TAUEX_CHECK(d.explorable_samples >= 1 && d.explorable_samples <= 1000000,
              ErrorCode::kInvalidArgument, "explorable_samples", "must be in [1, 1000000]");
  for (const auto& [name, value] : d.params) {
    bool declared = false;
    for (const auto& a : d.algorithms) {
      ParamSet p(findAlgorithm(available, a, "exploration").params);
      if (!p.has(name)) continue;
      declared = true;
      p.setNumber(name, value, "params");  // range and type check
    }
    TAUEX_CHECK(declared, ErrorCode::kInvalidParameter, "params." + name,
                "no algorithm of the study declares this parameter");
  }
}

std::vector<StudyRunKey> studyRuns(const ExplorationStudyDefinition& d) {
  std::vector<StudyRunKey> runs;
  for (const auto seed : d.seeds) {
    for (const auto& s : d.scenes) {
      for (const auto& a : d.algorithms) runs.push_back({a, s, seed});
    }
  }
  return runs;
}

std::int64_t studyRunCost(const std::string& algorithm, const std::string& scene) {
  // Milliseconds of one run to 30 units under the study's protocol, per algorithm and scene: the
  // mean `# wall_time_s` of seeds 1-3 of the default study (docs/data/study-default, one run at a
  // time on the shared 2-core machine; only the ratios matter). mer (the workspace variant, not
  // in the study) is mer_cspace's times their CPU ratio measured side by side (4240 / 6700).
  static const std::map<std::string, std::map<std::string, std::int64_t>> kMeasured = {
      {"cov", {{"E1", 655218}, {"E2", 309470}, {"E3", 38084}}},
      {"exp_tau_rrt_star", {{"E1", 45023}, {"E2", 34868}, {"E3", 26475}}},
      {"mer_cspace", {{"E1", 38788}, {"E2", 41008}, {"E3", 9694}}},
      {"mer", {{"E1", 24546}, {"E2", 25951}, {"E3", 6135}}},
      {"exp_d_rrt_star", {{"E1", 17114}, {"E2", 20238}, {"E3", 14398}}},
      {"exp_tau_rrt_star_v", {{"E1", 17031}, {"E2", 21940}, {"E3", 16718}}},
      {"exp_tau_rrt", {{"E1", 18080}, {"E2", 14885}, {"E3", 9317}}},
      {"set", {{"E1", 8315}, {"E2", 7746}, {"E3", 8549}}},
      {"rf", {{"E1", 4822}, {"E2", 6676}, {"E3", 6977}}}};
  auto mean = [](const std::map<std::string, std::int64_t>& by_scene) {
    std::int64_t sum = 0;
    for (const auto& [name, cost] : by_scene) sum += cost;
    return sum / static_cast<std::int64_t>(by_scene.size());
  };
  const auto it = kMeasured.find(algorithm);
  if (it == kMeasured.end()) {
    // an algorithm without a measurement: the mean of the others' means
    std::int64_t sum = 0;
    for (const auto& [name, by_scene] : kMeasured) sum += mean(by_scene);
    return sum / static_cast<std::int64_t>(kMeasured.size());
  }
  const auto at = it->second.find(scene);
  return at != it->second.end() ? at->second : mean(it->second);
}

std::vector<int> shardAssignment(const ExplorationStudyDefinition& d, int count) {
  TAUEX_CHECK(count >= 1, ErrorCode::kInvalidArgument, "shard", "needs N >= 1");
  const std::vector<StudyRunKey> all = studyRuns(d);
  struct Item {
    std::int64_t cost;
    std::uint64_t mix;  // position in the fixed permutation
    std::size_t index;  // in study order
  };
  std::vector<Item> items;
  items.reserve(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    // splitmix64 of the study index: a fixed permutation, the same with every standard library.
    std::uint64_t z = static_cast<std::uint64_t>(i) + 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    items.push_back({studyRunCost(all[i].algorithm, all[i].scene), z ^ (z >> 31), i});
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return std::make_tuple(-a.cost, a.mix, a.index) < std::make_tuple(-b.cost, b.mix, b.index);
  });
  // Longest first onto the least loaded shard: a heap of (load, shard), smallest first.
  using Slot = std::pair<std::int64_t, int>;
  std::priority_queue<Slot, std::vector<Slot>, std::greater<Slot>> shards;
  for (int s = 0; s < count; ++s) shards.push({0, s});
  std::vector<int> owner(all.size(), 0);
  for (const Item& item : items) {
    Slot slot = shards.top();
    shards.pop();
    owner[item.index] = slot.second;
    slot.first += item.cost;
    shards.push(slot);
  }
  return owner;
}

std::vector<StudyRunKey> shardRuns(const ExplorationStudyDefinition& d, const StudyShard& shard) {
  TAUEX_CHECK(shard.count >= 1 && shard.index >= 0 && shard.index < shard.count,
              ErrorCode::kInvalidArgument, "shard", "needs 0 <= I < N");
  const std::vector<StudyRunKey> all = studyRuns(d);
  const std::vector<int> owner = shardAssignment(d, shard.count);
  std::vector<StudyRunKey> mine;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (owner[i] == shard.index) mine.push_back(all[i]);
  }
  return mine;
}

double studyEnergyUnit(const std::vector<std::shared_ptr<const robot::RobotModel>>& robots,
                       const std::string& where) {
  TAUEX_CHECK(!robots.empty(), ErrorCode::kInvalidArgument, where, "no scene to take a robot from");
  for (const auto& r : robots) {
    TAUEX_CHECK(r->id() == robots.front()->id(), ErrorCode::kInvalidArgument, where,
                "the scenes use different robots ('" + robots.front()->id() + "', '" + r->id() +
                    "'), whose energy units differ: give the unit in N²·m²·s");
  }
  return robot::holdingEnergyUnit(*robots.front());
}

RunRequest studyRequest(const ExplorationStudyDefinition& d,
                        const std::vector<AlgorithmInfo>& available, const StudyRunKey& key,
                        const std::string& robot) {
  RunRequest r;
  r.kind = "exploration";
  r.robot = robot;
  r.scene = key.scene;
  r.algorithm = key.algorithm;
  r.params = ParamSet(findAlgorithm(available, key.algorithm, "exploration").params);
  if (r.params.has("sense_step")) r.params.setNumber("sense_step", kStudySenseStep, "params");
  bool min_gain_given = false;
  for (const auto& [name, value] : d.params) {
    if (r.params.has(name)) r.params.setNumber(name, value, "params");
    min_gain_given = min_gain_given || name == "min_gain";
  }
  if (!min_gain_given && r.params.has("min_gain") && r.params.has("resolution")) {
    const double cell = r.params.getDouble("resolution");
    r.params.setNumber("min_gain", 0.5 * cell * cell * cell, "params");
  }
  r.budget.energy_max = d.budgets.back() * d.energy_unit;
  r.seed = key.seed;
  r.label = "study " + key.algorithm + " " + key.scene + " " + std::to_string(key.seed);
  return r;
}

std::string runFilePath(const std::string& dir, const StudyRunKey& key) {
  return (fs::path(dir) / "runs" / key.algorithm / key.scene / (std::to_string(key.seed) + ".csv"))
      .string();
}

std::string explorableFilePath(const std::string& dir, const std::string& scene) {
  return (fs::path(dir) / "explorable" / (scene + ".csv")).string();
}

void writeExplorable(const std::string& path, const StudyExplorable& e) {
  std::ostringstream os;
  os.precision(17);
  os << "# tauex study explorable volume\n"
     << "scene," << e.scene << "\nrobot," << e.robot << "\nresolution," << e.resolution
     << "\nsamples," << e.samples << "\nscans," << e.volume.scans << "\ndraws," << e.volume.draws
     << "\nexplored_m3," << e.volume.explored_m3 << "\n";
  writeFileAtomically(path, os.str());
}

StudyExplorable readExplorable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  TAUEX_CHECK(static_cast<bool>(in), ErrorCode::kIoError, path, "cannot read");
  std::map<std::string, std::string> v;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    TAUEX_CHECK(comma != std::string::npos, ErrorCode::kParseError, path,
                "expected key,value lines, got '" + line + "'");
    v[line.substr(0, comma)] = line.substr(comma + 1);
  }
  StudyExplorable e;
  e.scene = fieldOf(v, "scene", path);
  e.robot = fieldOf(v, "robot", path);
  e.resolution = parseReal(fieldOf(v, "resolution", path), path);
  e.samples = static_cast<long long>(parseReal(fieldOf(v, "samples", path), path));
  e.volume.scans = static_cast<long long>(parseReal(fieldOf(v, "scans", path), path));
  e.volume.draws = static_cast<long long>(parseReal(fieldOf(v, "draws", path), path));
  e.volume.explored_m3 = parseReal(fieldOf(v, "explored_m3", path), path);
  return e;
}

void writeRunTrace(const std::string& path, const StudyRunTrace& trace) {
  writeFileAtomically(path, traceText(trace));
}

StudyRunTrace readRunTrace(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  TAUEX_CHECK(static_cast<bool>(in), ErrorCode::kIoError, path, "cannot read");
  StudyRunTrace t;
  std::map<std::string, std::string> header;
  std::string line;
  bool columns = false;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no);
    if (!columns) {
      if (line.rfind("# ", 0) == 0) {
        const auto comma = line.find(',');
        if (comma != std::string::npos) header[line.substr(2, comma - 2)] = line.substr(comma + 1);
        continue;
      }
      TAUEX_CHECK(line == "energy,explored,t,step", ErrorCode::kParseError, where,
                  "expected the column header energy,explored,t,step");
      columns = true;
      continue;
    }
    const std::vector<std::string> f = splitOn(line, ',');
    TAUEX_CHECK(f.size() == 4, ErrorCode::kParseError, where, "expected 4 fields");
    TracePoint p;
    p.energy = parseReal(f[0], where);
    p.explored = parseReal(f[1], where);
    p.t = parseReal(f[2], where);
    p.step = static_cast<int>(parseReal(f[3], where));
    t.points.push_back(p);
  }
  TAUEX_CHECK(columns, ErrorCode::kParseError, path, "no column header: not a study run file");
  const auto real = [&](const std::string& key) {
    return parseReal(fieldOf(header, key, path), path + ": " + key);
  };
  t.key.algorithm = fieldOf(header, "algorithm", path);
  t.key.scene = fieldOf(header, "scene", path);
  t.key.seed = parseSeed(fieldOf(header, "seed", path), path + ": seed");
  t.config = fieldOf(header, "config", path);
  t.stop_reason = fieldOf(header, "stop_reason", path);
  t.steps = static_cast<int>(real("steps"));
  t.energy = real("energy");
  t.energy_max = real("energy_max");
  t.time_s = real("time_s");
  t.explored = real("explored");
  t.wall_time_s = real("wall_time_s");
  if (header.count("scans") == 1) t.scans = static_cast<int>(real("scans"));
  if (header.count("max_torque_ratio") == 1) t.max_torque_ratio = real("max_torque_ratio");
  for (const auto& [key, value] : header) {
    if (key.rfind("metric.", 0) == 0) t.metrics[key.substr(7)] = real(key);
  }
  return t;
}

double exploredAt(const StudyRunTrace& trace, double energy) {
  double explored = 0.0;
  for (std::size_t i = 0; i < trace.points.size(); ++i) {
    double e = trace.points[i].energy;
    const bool stop_sensing = i + 1 == trace.points.size() && trace.stop_reason == "energy_budget";
    if (stop_sensing) e = std::min(e, trace.energy_max);
    if (e > energy) break;
    explored = std::max(explored, trace.points[i].explored);
  }
  return explored;
}

StudyRunSummary runStudy(const ExplorationStudyDefinition& d, const StudyShard& shard,
                         const StudyEnvironment& env, const std::string& dir, int jobs,
                         const StudyProgress& progress, const CancelToken* cancel) {
  validateStudy(d, env.algorithms);
  for (const auto& s : d.scenes) {
    TAUEX_CHECK(env.scenes.count(s) == 1 && env.scenes.at(s) != nullptr, ErrorCode::kUnknownScene,
                "scenes", "scene '" + s + "' is not available");
    const std::string& robot = env.scenes.at(s)->robot;
    TAUEX_CHECK(d.robot.empty() || robot == d.robot, ErrorCode::kInvalidArgument, "robot",
                "scene '" + s + "' is made for robot '" + robot + "', the study runs '" + d.robot +
                    "' (place it in the scene first)");
    TAUEX_CHECK(env.robots.count(robot) == 1 && env.robots.at(robot) != nullptr,
                ErrorCode::kUnknownRobot, "scenes",
                "robot '" + robot + "' of scene '" + s + "' is not available");
  }
  const std::vector<StudyRunKey> runs = shardRuns(d, shard);

  // The scenes' explorable volumes, the reference of the thresholds, at the study's resolution.
  for (const auto& name : d.scenes) {
    const auto& scene = env.scenes.at(name);
    const RunRequest first =
        studyRequest(d, env.algorithms, {d.algorithms.front(), name, 0}, scene->robot);
    const double resolution =
        first.params.has("resolution") ? first.params.getDouble("resolution") : 0.04;
    StudyExplorable e{name, scene->robot, resolution, d.explorable_samples, {}};
    const std::string path = explorableFilePath(dir, name);
    if (fs::exists(path)) {
      const StudyExplorable done = readExplorable(path);
      TAUEX_CHECK(
          done.robot == e.robot && done.resolution == e.resolution && done.samples == e.samples,
          ErrorCode::kInvalidArgument, path,
          "was made by a different study (robot, resolution or samples); use another "
          "--out directory or remove it");
      continue;
    }
    e.volume = explorableVolume(scene, env.robots.at(scene->robot), e.resolution, e.samples);
    writeExplorable(path, e);
  }

  StudyRunSummary summary;
  summary.runs = static_cast<long>(runs.size());
  std::vector<StudyRunKey> todo;
  std::vector<RunRequest> requests;
  for (const auto& key : runs) {
    const auto& scene = env.scenes.at(key.scene);
    RunRequest request = studyRequest(d, env.algorithms, key, scene->robot);
    const std::string path = runFilePath(dir, key);
    if (fs::exists(path)) {
      const StudyRunTrace done = readRunTrace(path);
      TAUEX_CHECK(done.config == requestFingerprint(request) && done.key == key,
                  ErrorCode::kInvalidArgument, path,
                  "was made by a different study (other parameters or budgets); use another "
                  "--out directory or remove it");
      ++summary.skipped;
      continue;
    }
    todo.push_back(key);
    requests.push_back(std::move(request));
  }

  std::mutex mutex;
  long done = summary.skipped;
  if (progress && !runs.empty()) progress(done, summary.runs, runs.front());
  parallelFor(static_cast<long>(todo.size()), jobs, [&](long i) {
    if (cancel != nullptr && cancel->canceled()) return;  // builds none of the runs left
    const StudyRunKey& key = todo[static_cast<std::size_t>(i)];
    session::RunSetup setup;
    setup.scene = env.scenes.at(key.scene);
    setup.robot = env.robots.at(setup.scene->robot);
    setup.request = requests[static_cast<std::size_t>(i)];
    setup.threads = 1;
    StudyRunTrace trace;
    trace.key = key;
    trace.config = requestFingerprint(setup.request);
    trace.energy_max = setup.request.budget.energy_max;
    TraceSink sink(trace);
    const auto t0 = std::chrono::steady_clock::now();
    const Finished fin =
        env.runner ? env.runner(setup, sink, cancel) : runs::execute(setup, sink, cancel).finished;
    trace.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // A canceled run is not a result: it is not written, so a resumed study runs it again.
    if (fin.reason == StopReason::kCanceled) return;
    trace.stop_reason = stopReasonName(fin.reason);
    trace.steps = fin.steps;
    trace.energy = fin.energy;
    trace.time_s = fin.t;
    trace.explored = fin.volumes.explored;
    trace.scans = fin.scans;
    trace.max_torque_ratio = fin.max_torque_ratio;
    trace.metrics = fin.metrics;
    writeRunTrace(runFilePath(dir, key), trace);
    std::lock_guard<std::mutex> lock(mutex);
    ++summary.ran;
    ++done;
    if (progress) progress(done, summary.runs, key);
  });
  return summary;
}

std::vector<StudyRunKey> missingRuns(const ExplorationStudyDefinition& d, const std::string& dir) {
  std::vector<StudyRunKey> missing;
  for (const auto& key : studyRuns(d)) {
    if (!fs::exists(runFilePath(dir, key))) missing.push_back(key);
  }
  return missing;
}

long mergeRunFiles(const ExplorationStudyDefinition& d, const std::vector<std::string>& shard_dirs,
                   const std::string& out_dir) {
  std::vector<std::string> sources;
  for (const auto& shard : shard_dirs) {
    TAUEX_CHECK(fs::is_directory(shard), ErrorCode::kIoError, shard, "is not a directory");
    std::error_code ec;
    if (!fs::equivalent(fs::path(shard), fs::path(out_dir), ec)) sources.push_back(shard);
  }
  for (const auto& key : studyRuns(d)) {
    const std::string target = runFilePath(out_dir, key);
    for (const auto& shard : sources) {
      const std::string source = runFilePath(shard, key);
      if (!fs::exists(source)) continue;
      const StudyRunTrace trace = readRunTrace(source);
      if (fs::exists(target)) {
        StudyRunTrace there = readRunTrace(target);
        there.wall_time_s = trace.wall_time_s;  // the same apart from timing
        TAUEX_CHECK(traceText(there) == traceText(trace), ErrorCode::kInvalidArgument, source,
                    "differs from " + target + " (the shards were made by different studies)");
        continue;
      }
      writeRunTrace(target, trace);
    }
  }
  for (const auto& scene : d.scenes) {
    const std::string target = explorableFilePath(out_dir, scene);
    for (const auto& shard : sources) {
      const std::string source = explorableFilePath(shard, scene);
      if (!fs::exists(source) || fs::exists(target)) continue;
      writeExplorable(target, readExplorable(source));
    }
  }
  return static_cast<long>(studyRuns(d).size() - missingRuns(d, out_dir).size());
}

}  // namespace tauex::experiments
