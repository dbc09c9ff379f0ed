#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace tauex::cli {

/// A plain-text table with aligned columns, for human-readable command output.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void addRow(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void print(std::ostream& os) const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// A number with a fixed count of decimals.
std::string fixed(double v, int decimals);

/// A progress bar on stderr for long work ("label [#####.....] 42/100 eta 3s"); redraws in
/// place on a terminal, prints a line every 10 % otherwise. Quiet when `enabled` is false.
class ProgressBar {
 public:
  ProgressBar(std::string label, long total, bool enabled = true);
  void update(long done);
  void finish();

 private:
  std::string label_;
  long total_;
  bool enabled_;
  bool tty_;
  long last_decile_ = -1;
  double start_s_;
};

}  // namespace tauex::cli
