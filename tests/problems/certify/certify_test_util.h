#pragma once
// Helpers the certify tests share.
#include <gtest/gtest.h>

#include <string>

#include "problems/certify/dual_bound.h"

namespace bladepath::certify::test {

// The problem as the bounds see it; a test failure if a face is not a
// quadric.
inline QuadricPath Quadrics(const Problem& p) {
  QuadricPath qp;
  std::string reason;
  EXPECT_TRUE(ToQuadricPath(p, &qp, &reason)) << reason;
  return qp;
}

}  // namespace bladepath::certify::test
