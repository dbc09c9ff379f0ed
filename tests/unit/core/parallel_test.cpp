#include "tauex/core/parallel.hpp"

#include <pthread.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace tauex {
namespace {

// A slot-wise result that depends only on the index.
double work(std::size_t i) {
  double x = static_cast<double>(i);
  for (int k = 0; k < 50; ++k) x = std::sin(x) + 1.0;
  return x;
}

TEST(ParallelFor, RunsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3, 8}) {
    for (std::size_t grain : {1, 7, 64}) {
      std::vector<std::atomic<int>> hits(1000);
      parallelFor(
          hits.size(), threads,
          [&](std::size_t i) {
            ++hits[i];
          },
          grain);
      for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << threads << " threads, grain " << grain;
    }
  }
  parallelFor(0, 4, [](std::size_t) {
    FAIL() << "no index in an empty range";
  });
}

TEST(ParallelFor, ResultsDoNotDependOnTheThreadCount) {
  std::vector<double> reference(5000);
  for (std::size_t i = 0; i < reference.size(); ++i) reference[i] = work(i);
  for (int threads : {0, 1, 2, 5, 64}) {
    std::vector<double> out(reference.size(), -1.0);
    parallelFor(
        out.size(), threads,
        [&](std::size_t i) {
          out[i] = work(i);
        },
        16);
    EXPECT_EQ(out, reference) << threads << " threads";
  }
}

TEST(ParallelFor, RethrowsTheBodysExceptionAndStaysUsable) {
  EXPECT_THROW(parallelFor(
                   200, 3,
                   [](std::size_t i) {
                     if (i == 77) throw std::runtime_error("body");
                   },
                   4),
               std::runtime_error);
  std::atomic<long> sum{0};
  parallelFor(100, 3, [&](std::size_t i) {
    sum += static_cast<long>(i);
  });
  EXPECT_EQ(sum.load(), 4950);
}

TEST(ParallelFor, NestedLoopsRunSeriallyInsideTheOuterOne) {
  std::vector<std::atomic<int>> hits(40 * 30);
  parallelFor(40, 4, [&](std::size_t i) {
    parallelFor(30, 4, [&](std::size_t j) {
      ++hits[i * 30 + j];
    });
  });
  for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
}

TEST(ParallelFor, ConcurrentCallersShareThePool) {
  std::vector<std::vector<double>> out(4, std::vector<double>(3000, 0.0));
  std::vector<std::thread> callers;
  for (std::size_t c = 0; c < out.size(); ++c) {
    callers.emplace_back([&out, c] {
      parallelFor(
          out[c].size(), 3,
          [&](std::size_t i) {
            out[c][i] = work(i + c);
          },
          8);
    });
  }
  for (auto& t : callers) t.join();
  for (std::size_t c = 0; c < out.size(); ++c) {
    for (std::size_t i = 0; i < out[c].size(); i += 97) ASSERT_EQ(out[c][i], work(i + c));
  }
}

TEST(ParallelFor, ResolvesThreadCounts) {
  EXPECT_EQ(resolveThreads(3), 3);
  EXPECT_EQ(resolveThreads(1000), 64);
  EXPECT_GE(resolveThreads(0), 1);
  EXPECT_EQ(resolveThreads(-2), resolveThreads(0));
}

TEST(WorkerThreads, RunsTheBodyOncePerIndexUnderItsNameAndJoins) {
  std::vector<std::atomic<int>> hits(3);
  std::vector<std::string> names(3);
  WorkerThreads threads("tauex-test", 2, [&](std::size_t i) {
    ++hits[i];
    char name[16] = {};
    pthread_getname_np(pthread_self(), name, sizeof name);
    names[i] = name;
  });
  threads.start("tauex-test-long-name", 1, [&](std::size_t i) {
    ++hits[2 + i];
    char name[16] = {};
    pthread_getname_np(pthread_self(), name, sizeof name);
    names[2 + i] = name;
  });
  EXPECT_EQ(threads.size(), 3u);
  threads.join();
  threads.join();
  EXPECT_EQ(threads.size(), 0u);
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_EQ(names, (std::vector<std::string>{"tauex-test-0", "tauex-test-1", "tauex-test-long"}));
}

}  // namespace
}  // namespace tauex
