#include "cli/args.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "tauex/core/error.hpp"

namespace tauex::cli {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& value_options,
           const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      std::optional<std::string> inline_value;
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if ((flags.count(name) > 0 || name == "help") && !inline_value) {
        flags_.insert(name);
      } else if (value_options.count(name) > 0) {
        if (inline_value) {
          options_[name] = *inline_value;
        } else {
          TAUEX_CHECK(i + 1 < argv.size(), ErrorCode::kInvalidArgument, "--" + name,
                      "expects a value");
          options_[name] = argv[++i];
        }
      } else {
        throw Error(ErrorCode::kInvalidArgument, "--" + name, "unknown option (see --help)");
      }
    } else {
      positionals_.push_back(a);
    }
  }
}

std::optional<std::string> Args::option(const std::string& name) const {
  const auto it = options_.find(name);
  if (it == options_.end()) return std::nullopt;
  return it->second;
}

std::string Args::option(const std::string& name, const std::string& fallback) const {
  return option(name).value_or(fallback);
}

bool Args::help(const char* usage) const {
  if (flag("help")) std::cout << usage;
  return flag("help");
}

std::string Args::required(const std::string& name) const {
  const auto v = option(name);
  TAUEX_CHECK(v.has_value(), ErrorCode::kInvalidArgument, "--" + name, "is required");
  return *v;
}

long long Args::integer(const std::string& name, long long fallback, long long min,
                        long long max) const {
  const auto v = number(name);
  if (!v) return fallback;
  TAUEX_CHECK(
      *v >= static_cast<double>(min) && *v <= static_cast<double>(max) && *v == std::floor(*v),
      ErrorCode::kInvalidArgument, "--" + name,
      "must be an integer from " + std::to_string(min) + " to " + std::to_string(max));
  return static_cast<long long>(*v);
}

std::optional<double> Args::number(const std::string& name) const {
  const auto v = option(name);
  if (!v) return std::nullopt;
  char* end = nullptr;
  const double d = std::strtod(v->c_str(), &end);
  TAUEX_CHECK(end != v->c_str() && *end == '\0', ErrorCode::kInvalidArgument, "--" + name,
              "'" + *v + "' is not a number");
  return d;
}

std::set<std::string> usageValueOptions(const std::string& usage) {
  std::set<std::string> names;
  std::istringstream lines(usage);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t start = line.find_first_not_of(' ');
    if (start == std::string::npos || line.compare(start, 2, "--") != 0) continue;
    const std::size_t end = line.find(' ', start);
    if (end != std::string::npos && end + 1 < line.size() &&
        std::isupper(static_cast<unsigned char>(line[end + 1]))) {
      names.insert(line.substr(start + 2, end - start - 2));
    }
  }
  return names;
}

std::vector<double> parseNumberList(const std::string& text, const std::string& where) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    TAUEX_CHECK(used > 0 && used == item.size() && std::isfinite(v), ErrorCode::kInvalidArgument,
                where, "'" + item + "' is not a number");
    values.push_back(v);
  }
  return values;
}

io::Catalog loadCatalog(const std::string& dir) {
  io::Catalog catalog = io::Catalog::load(dir);
  for (const auto& message : catalog.skipped()) std::cerr << "warning: " << message << "\n";
  return catalog;
}

}  // namespace tauex::cli
