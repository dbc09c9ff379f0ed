#pragma once

#include <string>
#include <vector>

namespace tauex::server {

/// CPU numbers from a list such as "1", "0-1" or "0,2-3" (sorted, without repeats).
/// \throws tauex::Error invalid_argument naming `where` when the list is malformed or names a
///         CPU this process may not run on (the error lists the ones it may).
std::vector<int> parseCpuList(const std::string& text, const std::string& where);

/// The CPUs this process may run on, e.g. "0-1".
std::string allowedCpus();

/// Restricts the calling thread to `cpus`; threads it starts afterwards inherit that. Empty:
/// leaves the thread as it is. \return false when the operating system refuses.
bool pinCurrentThread(const std::vector<int>& cpus);

}  // namespace tauex::server
