#pragma once

#include <map>
#include <string>
#include <vector>

namespace tauex {

/// The type of a declared parameter.
enum class ParamType { kInt, kDouble, kBool, kString };

/// Stable name of a ParamType: "int", "double", "bool", "string".
const char* paramTypeName(ParamType type);

/// One declared, documented parameter with its default and range (as OMPL's declareParam).
/// Numeric ranges are closed: min ≤ value ≤ max. String parameters may list their choices.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  double default_number = 0.0;       ///< default of int/double/bool (bool: 0 or 1)
  std::string default_string;        ///< default of string parameters
  double min = 0.0;                  ///< inclusive lower bound of numeric parameters
  double max = 0.0;                  ///< inclusive upper bound of numeric parameters
  std::vector<std::string> choices;  ///< allowed values of string parameters (empty: any)
  std::string unit;                  ///< SI unit, e.g. "s", "rad", "J"; empty if unitless
  std::string doc;                   ///< one sentence for users

  static ParamSpec integer(std::string name, long long def, long long lo, long long hi,
                           std::string doc, std::string unit = "");
  static ParamSpec real(std::string name, double def, double lo, double hi, std::string doc,
                        std::string unit = "");
  static ParamSpec boolean(std::string name, bool def, std::string doc);
  static ParamSpec text(std::string name, std::string def, std::vector<std::string> choices,
                        std::string doc);
};

/// A value of a parameter: numbers (int, double, bool) as double, strings as string.
struct ParamValue {
  double number = 0.0;
  std::string text;
};

/// Parameter values checked against their specs. Construct from the specs (every parameter at
/// its default), then `set` the values a user gave; `set` throws tauex::Error with code
/// invalid_parameter naming the parameter when it is unknown, of the wrong type or out of range.
class ParamSet {
 public:
  ParamSet() = default;
  explicit ParamSet(std::vector<ParamSpec> specs);

  /// Sets a numeric (int/double/bool) parameter. `where` prefixes error locations.
  void setNumber(const std::string& name, double value, const std::string& where = "params");
  /// Sets a string parameter.
  void setString(const std::string& name, const std::string& value,
                 const std::string& where = "params");

  double getDouble(const std::string& name) const;
  long long getInt(const std::string& name) const;
  bool getBool(const std::string& name) const;
  const std::string& getString(const std::string& name) const;

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;
  bool has(const std::string& name) const { return find(name) != nullptr; }

 private:
  const ParamValue& value(const std::string& name, ParamType expected) const;

  std::vector<ParamSpec> specs_;
  std::map<std::string, ParamValue> values_;
};

}  // namespace tauex
