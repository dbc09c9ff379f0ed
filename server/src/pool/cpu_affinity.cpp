#include "pool/cpu_affinity.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cctype>

#include "tauex/core/error.hpp"

namespace tauex::server {

namespace {

cpu_set_t processCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) {
    for (int c = 0; c < CPU_SETSIZE; ++c) CPU_SET(c, &set);
  }
  return set;
}

/// A non-negative decimal number at text[pos...]; advances pos. -1 when there is none.
int readNumber(const std::string& text, std::size_t& pos) {
  if (pos >= text.size() || !std::isdigit(static_cast<unsigned char>(text[pos]))) return -1;
  long v = 0;
  while (pos < text.size() && std::isdigit(static_cast<unsigned char>(text[pos]))) {
    v = v * 10 + (text[pos++] - '0');
    if (v >= CPU_SETSIZE) return CPU_SETSIZE;
  }
  return static_cast<int>(v);
}

}  // namespace

std::string allowedCpus() {
  const cpu_set_t set = processCpus();
  std::string out;
  for (int c = 0; c < CPU_SETSIZE;) {
    if (!CPU_ISSET(c, &set)) {
      ++c;
      continue;
    }
    int last = c;
    while (last + 1 < CPU_SETSIZE && CPU_ISSET(last + 1, &set)) ++last;
    if (!out.empty()) out += ",";
    out += std::to_string(c);
    if (last > c) out += "-" + std::to_string(last);
    c = last + 1;
  }
  return out;
}

std::vector<int> parseCpuList(const std::string& text, const std::string& where) {
  const std::string expected = "a CPU list such as 1, 0-1 or 0,2-3";
  std::vector<int> cpus;
  std::size_t pos = 0;
  for (;;) {
    const int first = readNumber(text, pos);
    int last = first;
    if (first >= 0 && pos < text.size() && text[pos] == '-') {
      ++pos;
      last = readNumber(text, pos);
    }
    TAUEX_CHECK(first >= 0 && last >= first, ErrorCode::kInvalidArgument, where,
                "'" + text + "' is not " + expected);
    const cpu_set_t allowed = processCpus();
    for (int c = first; c <= last; ++c) {
      TAUEX_CHECK(c < CPU_SETSIZE && CPU_ISSET(c, &allowed), ErrorCode::kInvalidArgument, where,
                  "CPU " + std::to_string(c) + " is not one this process may run on (" +
                      allowedCpus() + ")");
      cpus.push_back(c);
    }
    if (pos == text.size()) break;
    TAUEX_CHECK(text[pos] == ',', ErrorCode::kInvalidArgument, where,
                "'" + text + "' is not " + expected);
    ++pos;
  }
  std::sort(cpus.begin(), cpus.end());
  cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
  return cpus;
}

bool pinCurrentThread(const std::vector<int>& cpus) {
  if (cpus.empty()) return true;
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int c : cpus) CPU_SET(c, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

}  // namespace tauex::server
