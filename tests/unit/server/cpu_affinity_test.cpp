#include "pool/cpu_affinity.hpp"

#include <pthread.h>
#include <sched.h>

#include <thread>

#include <gtest/gtest.h>

#include "pool/job_pool.hpp"
#include "testing/matchers.hpp"

namespace tauex::server {
namespace {

std::vector<int> threadCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(pthread_getaffinity_np(pthread_self(), sizeof set, &set), 0);
  std::vector<int> out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) out.push_back(c);
  }
  return out;
}

TEST(CpuAffinity, ListsReadSortedWithoutRepeats) {
  const std::vector<int> allowed = parseCpuList(allowedCpus(), "--run-cpus");
  ASSERT_FALSE(allowed.empty());
  EXPECT_EQ(allowed, threadCpus());
  const std::string first = std::to_string(allowed.front());
  EXPECT_EQ(parseCpuList(first, "x"), std::vector<int>{allowed.front()});
  EXPECT_EQ(parseCpuList(first + "," + first + "-" + first, "x"),
            std::vector<int>{allowed.front()});
  if (allowed.size() >= 2 && allowed[1] == allowed[0] + 1) {
    const std::string second = std::to_string(allowed[1]);
    EXPECT_EQ(parseCpuList(second + "," + first, "x"), (std::vector<int>{allowed[0], allowed[1]}));
    EXPECT_EQ(parseCpuList(first + "-" + second, "x"), (std::vector<int>{allowed[0], allowed[1]}));
  }
}

TEST(CpuAffinity, BadListsNameTheOption) {
  for (const std::string bad : {"", "x", "1-", "-1", "2-1", "0,", ",0", "0;1", "0 1", "1.5"}) {
    TAUEX_EXPECT_ERROR(parseCpuList(bad, "--io-cpus"), ErrorCode::kInvalidArgument, "--io-cpus");
  }
  // A CPU the process may not run on is named with the ones it may.
  TAUEX_EXPECT_ERROR(parseCpuList("100000", "--run-cpus"), ErrorCode::kInvalidArgument,
                     "--run-cpus");
  try {
    parseCpuList(std::to_string(CPU_SETSIZE - 1), "--run-cpus");
    ADD_FAILURE() << "CPU " << CPU_SETSIZE - 1 << " accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(allowedCpus()), std::string::npos) << e.what();
  }
}

TEST(CpuAffinity, PoolWorkersRunOnTheirCpus) {
  const std::vector<int> allowed = threadCpus();
  const std::vector<int> one = {allowed.back()};
  std::vector<int> seen;
  {
    JobPool pool(1, one);
    pool.submit([&] {
      seen = threadCpus();
    });
    pool.stop();
  }
  EXPECT_EQ(seen, one);
  // Empty: the thread stays as it is; the caller's own placement is untouched.
  std::thread t([&] {
    EXPECT_TRUE(pinCurrentThread({}));
    seen = threadCpus();
  });
  t.join();
  EXPECT_EQ(seen, allowed);
  EXPECT_EQ(threadCpus(), allowed);
}

}  // namespace
}  // namespace tauex::server
