#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tauex/io/catalog.hpp"

namespace tauex::cli {

/// Command-line arguments of one subcommand: positionals in order, `--name value` options and
/// `--flag` switches. Declared options (and --help) are the only ones accepted, so a typo is an
/// error that names the option.
class Args {
 public:
  /// \param argv the arguments after the subcommand name.
  /// \param value_options options that take a value (without "--").
  /// \param flags switches without a value (without "--").
  /// \throws tauex::Error (invalid_argument) for an undeclared option or a missing value.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& value_options,
       const std::set<std::string>& flags);

  const std::vector<std::string>& positionals() const { return positionals_; }
  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  /// Whether --help was given; then prints `usage` on stdout.
  bool help(const char* usage) const;
  std::optional<std::string> option(const std::string& name) const;
  std::string option(const std::string& name, const std::string& fallback) const;
  /// An option that must be given. \throws tauex::Error invalid_argument when it is not.
  std::string required(const std::string& name) const;
  /// A numeric option; throws naming the option if it is not a number.
  std::optional<double> number(const std::string& name) const;
  /// An integer option in [min, max], `fallback` when absent; throws naming the option if it is
  /// not such an integer.
  long long integer(const std::string& name, long long fallback, long long min,
                    long long max) const;

 private:
  std::vector<std::string> positionals_;
  std::set<std::string> flags_;
  std::map<std::string, std::string> options_;
};

/// The options a usage text documents as taking a value: those of its lines that begin (after
/// spaces) with `--name VALUE`, VALUE in capitals, so that the text is the command's table.
std::set<std::string> usageValueOptions(const std::string& usage);

/// The largest --seed (the doubles of Args::number hold every integer up to it).
constexpr long long kMaxSeed = 1LL << 53;

/// Parses "a,b,c" into finite numbers; `where` names the option in errors.
/// \throws tauex::Error (invalid_argument) for an item that is not a finite number.
std::vector<double> parseNumberList(const std::string& text, const std::string& where);

/// Loads the robots and scenes of `dir` (io::Catalog::load) and prints a warning on stderr
/// for each JSON file there that is not a scene or robot and was skipped.
/// \throws tauex::Error as io::Catalog::load.
io::Catalog loadCatalog(const std::string& dir);

/// One subcommand of `tauex`.
struct Command {
  std::string name;
  std::string summary;  ///< one line for `tauex --help`
  int (*run)(const std::vector<std::string>& argv);
};

Command robotsCommand();
Command scenesCommand();
Command energyCommand();
Command runCommand();
Command serveCommand();
Command planCommand();
Command experimentCommand();

/// `tauex experiment exploration --out DIR [...]`: argv are the arguments after "experiment".
int runExplorationStudyCommand(const std::vector<std::string>& argv);
/// `tauex experiment merge OUT DIR...`: argv are the arguments after "experiment".
int runStudyMergeCommand(const std::vector<std::string>& argv);
/// `tauex experiment shards --shards N [...]`: argv are the arguments after "experiment".
int runStudyShardsCommand(const std::vector<std::string>& argv);
/// `tauex experiment report DIR[=LABEL]... [--out FILE] [--csv FILE] [--alpha A]`: the claims
/// of chapter 5 tested on finished study directories. argv are the arguments after "experiment".
int runStudyReportCommand(const std::vector<std::string>& argv);

}  // namespace tauex::cli
