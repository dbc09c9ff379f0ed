#include "tauex/io/json_reader.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tauex::io {

using nlohmann::json;

JsonReader::JsonReader(const json& value, std::string path, ErrorCode code)
    : value_(value), path_(std::move(path)), code_(code) {
  TAUEX_CHECK(value_.is_object(), code_, path_.empty() ? "(root)" : path_,
              std::string("expected an object, got ") + value_.type_name());
}

std::string JsonReader::pathOf(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool JsonReader::has(const std::string& key) const {
  return value_.contains(key) && !value_.at(key).is_null();
}

const json& JsonReader::raw(const std::string& key) {
  read_.insert(key);
  TAUEX_CHECK(value_.contains(key), code_, pathOf(key), "is required");
  return value_.at(key);
}

namespace {
double asNumber(const json& v, const std::string& where, ErrorCode code) {
  TAUEX_CHECK(v.is_number(), code, where, std::string("must be a number, got ") + v.type_name());
  const double d = v.get<double>();
  TAUEX_CHECK(std::isfinite(d), code, where, "must be finite");
  return d;
}
}  // namespace

double JsonReader::number(const std::string& key) {
  return asNumber(raw(key), pathOf(key), code_);
}

double JsonReader::number(const std::string& key, double fallback) {
  return given(key) ? number(key) : fallback;
}

long long JsonReader::integer(const std::string& key) {
  const json& v = raw(key);
  TAUEX_CHECK(
      v.is_number_integer() || (v.is_number() && v.get<double>() == std::floor(v.get<double>())),
      code_, pathOf(key), std::string("must be an integer, got ") + v.type_name());
  return v.get<long long>();
}

long long JsonReader::integer(const std::string& key, long long fallback) {
  return given(key) ? integer(key) : fallback;
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
  if (!given(key)) return fallback;
  const json& v = value_.at(key);
  TAUEX_CHECK(v.is_boolean(), code_, pathOf(key),
              std::string("must be true or false, got ") + v.type_name());
  return v.get<bool>();
}

std::string JsonReader::string(const std::string& key) {
  const json& v = raw(key);
  TAUEX_CHECK(v.is_string(), code_, pathOf(key),
              std::string("must be a string, got ") + v.type_name());
  return v.get<std::string>();
}

std::string JsonReader::string(const std::string& key, const std::string& fallback) {
  return given(key) ? string(key) : fallback;
}

std::vector<double> JsonReader::numbers(const std::string& key) {
  const json& v = raw(key);
  TAUEX_CHECK(v.is_array(), code_, pathOf(key),
              std::string("must be an array of numbers, got ") + v.type_name());
  std::vector<double> out;
  for (const auto& [item, where] : array(key)) out.push_back(asNumber(*item, where, code_));
  return out;
}

Vec3 JsonReader::vec3(const std::string& key) {
  const std::vector<double> v = numbers(key);
  TAUEX_CHECK(v.size() == 3, code_, pathOf(key),
              "must have 3 numbers, got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

Vec3 JsonReader::vec3(const std::string& key, const Vec3& fallback) {
  return given(key) ? vec3(key) : fallback;
}

Pose JsonReader::pose(const std::string& key) {
  if (!given(key)) return Pose::Identity();
  JsonReader p = object(key);
  const Vec3 xyz = p.vec3("xyz", Vec3::Zero());
  const Vec3 rpy = p.vec3("rpy", Vec3::Zero());
  p.finish();
  return poseFromXyzRpy(xyz, rpy);
}

JsonReader JsonReader::object(const std::string& key) {
  return JsonReader(raw(key), pathOf(key), code_);
}

std::vector<std::pair<const json*, std::string>> JsonReader::array(const std::string& key) {
  const json& v = raw(key);
  TAUEX_CHECK(v.is_array(), code_, pathOf(key),
              std::string("must be an array, got ") + v.type_name());
  std::vector<std::pair<const json*, std::string>> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.emplace_back(&v[i], pathOf(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

void JsonReader::finish() const {
  for (const auto& [key, unused] : value_.items()) {
    TAUEX_CHECK(read_.count(key) > 0, code_, pathOf(key), "unknown key");
  }
}

json parseJson(const std::string& text, const std::string& where) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // A parse_error, or out_of_range.406 for a number beyond double's range ("1e400"). nlohmann
    // reports "[json.exception.parse_error.101] parse error at line 3, column 5: ...".
    std::string msg = e.what();
    const auto pos = msg.find("] ");
    if (pos != std::string::npos) msg = msg.substr(pos + 2);
    throw Error(ErrorCode::kParseError, where, "not valid JSON: " + msg);
  }
}

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  TAUEX_CHECK(in.good(), ErrorCode::kIoError, path, "cannot open file for reading");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

json readJsonFile(const std::string& path) {
  return parseJson(readTextFile(path), path);
}

void writeTextFile(const std::string& path, const std::string& text) {
  // A temporary name of this process and call, so that processes writing the same file at once
  // (shards of one study sharing a directory) never rename each other's half-written files.
  static std::atomic<unsigned long> counter{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(++counter);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    TAUEX_CHECK(out.good(), ErrorCode::kIoError, path, "cannot open file for writing");
    out << text;
    out.flush();
    if (!out.good()) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);  // a failed write (a full disk) leaves nothing
      throw Error(ErrorCode::kIoError, path, "write failed");
    }
  }
  // Durable before it is visible: the data reach the disk before the rename, and the rename
  // before this returns (a crash leaves the old file or the new one, complete).
  const auto sync = [](const std::string& name, int flags) {  // 0 or the errno
    const int fd = ::open(name.c_str(), flags | O_CLOEXEC);
    if (fd < 0) return errno;
    const int e = ::fsync(fd) == 0 ? 0 : errno;
    ::close(fd);
    return e;
  };
  if (const int e = sync(tmp, O_RDONLY); e != 0) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw Error(ErrorCode::kIoError, path, std::string("fsync failed: ") + std::strerror(e));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  TAUEX_CHECK(!ec, ErrorCode::kIoError, path, "cannot rename temp file: " + ec.message());
  const std::string dir = std::filesystem::path(path).parent_path().string();
  (void)sync(dir.empty() ? "." : dir, O_RDONLY | O_DIRECTORY);
}

}  // namespace tauex::io
