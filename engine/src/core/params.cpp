#include "tauex/core/params.hpp"

#include <cmath>
#include <sstream>

#include "tauex/core/error.hpp"

namespace tauex {

const char* paramTypeName(ParamType type) {
  switch (type) {
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kBool: return "bool";
    case ParamType::kString: return "string";
  }
  return "unknown";
}

namespace {

ParamSpec numeric(std::string name, ParamType type, double def, double lo, double hi,
                  std::string doc, std::string unit) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = type;
  s.default_number = def;
  s.min = lo;
  s.max = hi;
  s.doc = std::move(doc);
  s.unit = std::move(unit);
  return s;
}

}  // namespace

ParamSpec ParamSpec::integer(std::string name, long long def, long long lo, long long hi,
                             std::string doc, std::string unit) {
  return numeric(std::move(name), ParamType::kInt, static_cast<double>(def),
                 static_cast<double>(lo), static_cast<double>(hi), std::move(doc), std::move(unit));
}

ParamSpec ParamSpec::real(std::string name, double def, double lo, double hi, std::string doc,
                          std::string unit) {
  return numeric(std::move(name), ParamType::kDouble, def, lo, hi, std::move(doc), std::move(unit));
}

ParamSpec ParamSpec::boolean(std::string name, bool def, std::string doc) {
  return numeric(std::move(name), ParamType::kBool, def ? 1.0 : 0.0, 0.0, 1.0, std::move(doc), "");
}

ParamSpec ParamSpec::text(std::string name, std::string def, std::vector<std::string> choices,
                          std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::kString;
  s.default_string = std::move(def);
  s.choices = std::move(choices);
  s.doc = std::move(doc);
  return s;
}

ParamSet::ParamSet(std::vector<ParamSpec> specs) : specs_(std::move(specs)) {
  for (const auto& s : specs_) values_[s.name] = ParamValue{s.default_number, s.default_string};
}

const ParamSpec* ParamSet::find(const std::string& name) const {
  for (const auto& s : specs_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

namespace {

std::string knownNames(const std::vector<ParamSpec>& specs) {
  std::ostringstream os;
  for (std::size_t i = 0; i < specs.size(); ++i) os << (i ? ", " : "") << specs[i].name;
  return os.str();
}

std::string formatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

void ParamSet::setNumber(const std::string& name, double value, const std::string& where) {
  const std::string at = where + "." + name;
  const ParamSpec* spec = find(name);
  TAUEX_CHECK(spec != nullptr, ErrorCode::kInvalidParameter, at,
              "unknown parameter (known: " + knownNames(specs_) + ")");
  TAUEX_CHECK(spec->type != ParamType::kString, ErrorCode::kInvalidParameter, at,
              "expected a string");
  TAUEX_CHECK(std::isfinite(value), ErrorCode::kInvalidParameter, at, "must be finite");
  if (spec->type == ParamType::kInt || spec->type == ParamType::kBool) {
    TAUEX_CHECK(
        value == std::floor(value), ErrorCode::kInvalidParameter, at,
        std::string("expected ") + (spec->type == ParamType::kInt ? "an integer" : "a boolean"));
  }
  TAUEX_CHECK(value >= spec->min && value <= spec->max, ErrorCode::kInvalidParameter, at,
              formatNumber(value) + " is outside [" + formatNumber(spec->min) + ", " +
                  formatNumber(spec->max) + "]");
  values_[name].number = value;
}

void ParamSet::setString(const std::string& name, const std::string& value,
                         const std::string& where) {
  const std::string at = where + "." + name;
  const ParamSpec* spec = find(name);
  TAUEX_CHECK(spec != nullptr, ErrorCode::kInvalidParameter, at,
              "unknown parameter (known: " + knownNames(specs_) + ")");
  TAUEX_CHECK(spec->type == ParamType::kString, ErrorCode::kInvalidParameter, at,
              std::string("expected ") + paramTypeName(spec->type));
  if (!spec->choices.empty()) {
    bool ok = false;
    std::string all;
    for (const auto& c : spec->choices) {
      ok = ok || c == value;
      all += (all.empty() ? "" : ", ") + c;
    }
    TAUEX_CHECK(ok, ErrorCode::kInvalidParameter, at, "'" + value + "' is not one of: " + all);
  }
  values_[name].text = value;
}

const ParamValue& ParamSet::value(const std::string& name, ParamType expected) const {
  const ParamSpec* spec = find(name);
  TAUEX_CHECK(spec != nullptr, ErrorCode::kInvalidParameter, name, "parameter not declared");
  TAUEX_CHECK(spec->type == expected, ErrorCode::kInvalidParameter, name,
              std::string("parameter is ") + paramTypeName(spec->type) + ", read as " +
                  paramTypeName(expected));
  return values_.at(name);
}

double ParamSet::getDouble(const std::string& name) const {
  const ParamSpec* spec = find(name);
  // Integers read as doubles are fine; the reverse is not.
  if (spec != nullptr && spec->type == ParamType::kInt) return values_.at(name).number;
  return value(name, ParamType::kDouble).number;
}

long long ParamSet::getInt(const std::string& name) const {
  return static_cast<long long>(value(name, ParamType::kInt).number);
}

bool ParamSet::getBool(const std::string& name) const {
  return value(name, ParamType::kBool).number != 0.0;
}

const std::string& ParamSet::getString(const std::string& name) const {
  return value(name, ParamType::kString).text;
}

}  // namespace tauex
