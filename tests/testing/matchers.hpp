#pragma once

#include <string>

#include <gtest/gtest.h>

#include "tauex/core/error.hpp"
#include "tauex/core/types.hpp"

namespace tauex::testing {

/// Whether two matrices agree entry-wise to `tol`, with a readable failure message.
template <typename A, typename B>
::testing::AssertionResult matricesNear(const A& a, const B& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a-b| = " << err << " > " << tol << "\na =\n"
                                       << a << "\nb =\n"
                                       << b;
}

/// Expects `stmt` to throw tauex::Error with `code` whose location contains `where`.
#define TAUEX_EXPECT_ERROR(stmt, expected_code, where_part)                               \
  do {                                                                                    \
    try {                                                                                 \
      stmt;                                                                               \
      ADD_FAILURE() << "expected tauex::Error " << ::tauex::errorCodeName(expected_code); \
    } catch (const ::tauex::Error& e) {                                                   \
      EXPECT_EQ(e.code(), expected_code) << e.what();                                     \
      EXPECT_NE(std::string(e.where()).find(where_part), std::string::npos) << e.what();  \
    }                                                                                     \
  } while (false)

/// The scenes directory of the source tree.
inline std::string scenesDir() {
  return std::string(TAUEX_SOURCE_DIR) + "/scenes";
}

}  // namespace tauex::testing
