#include "tauex/coverage/set_cover.hpp"

#include <algorithm>
#include <queue>
#include <string>

#include "tauex/core/error.hpp"

namespace tauex::coverage {

namespace {

void checkElements(const std::vector<ElementId>& elements, std::size_t universe_size,
                   const std::string& where) {
  for (std::size_t i = 0; i < elements.size(); ++i) {
    TAUEX_CHECK(elements[i] < universe_size, ErrorCode::kInvalidArgument,
                where + "[" + std::to_string(i) + "]",
                "element id " + std::to_string(elements[i]) + " is outside the universe of " +
                    std::to_string(universe_size) + " elements");
  }
}

// A queue entry: a candidate and the gain it had when last evaluated (an upper bound now).
struct Entry {
  std::size_t gain;
  std::size_t candidate;
};

// Max-heap on gain; among equal gains the lowest candidate index comes first.
struct EntryLess {
  bool operator()(const Entry& a, const Entry& b) const {
    if (a.gain != b.gain) return a.gain < b.gain;
    return a.candidate > b.candidate;
  }
};

}  // namespace

SetCoverResult greedySetCover(std::size_t universe_size,
                              const std::vector<std::vector<ElementId>>& candidates,
                              const std::vector<ElementId>& initial) {
  checkElements(initial, universe_size, "initial");
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    checkElements(candidates[k], universe_size, "candidates[" + std::to_string(k) + "]");
  }

  std::vector<char> covered(universe_size, 0);
  SetCoverResult result;
  for (const ElementId e : initial) {
    if (!covered[e]) {
      covered[e] = 1;
      ++result.covered_count;
    }
  }

  // Each candidate's distinct elements, so that duplicates count once.
  std::vector<std::vector<ElementId>> sets(candidates);
  for (auto& set : sets) {
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
  }
  const auto gain_of = [&](std::size_t k) {
    ++result.gain_evaluations;
    std::size_t gain = 0;
    for (const ElementId e : sets[k]) gain += covered[e] ? 0 : 1;
    return gain;
  };

  std::priority_queue<Entry, std::vector<Entry>, EntryLess> queue;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::size_t gain = gain_of(k);
    if (gain > 0) queue.push({gain, k});
  }

  while (!queue.empty()) {
    Entry top = queue.top();
    queue.pop();
    top.gain = gain_of(top.candidate);
    if (top.gain == 0) continue;
    // The fresh gain must beat every other (upper-bound) key, ties by index, else re-queue.
    if (!queue.empty() && EntryLess{}(top, queue.top())) {
      queue.push(top);
      continue;
    }
    for (const ElementId e : sets[top.candidate]) covered[e] = 1;
    result.covered_count += top.gain;
    result.chosen.push_back(top.candidate);
    result.gains.push_back(top.gain);
  }

  // The loop ran until no candidate adds anything: what is left, nothing covers.
  for (std::size_t e = 0; e < universe_size; ++e) {
    if (!covered[e]) result.uncoverable.push_back(static_cast<ElementId>(e));
  }
  return result;
}

}  // namespace tauex::coverage
