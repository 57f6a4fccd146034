#include "common/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace singulate {
namespace {

TEST(Problems, CollectsEveryProblemAndThrowsThemTogether) {
  Problems p;
  EXPECT_TRUE(p.check(true, "a.yaml", "x", "never"));
  EXPECT_FALSE(p.check(false, "a.yaml", "camera.fx", "must be positive, got -1"));
  p.add("a.yaml", "items[0].type", "unknown item type 'nope'");
  ASSERT_EQ(p.list().size(), 2u);
  try {
    p.throwIfAny();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().size(), 2u);
    EXPECT_STREQ(e.what(),
                 "a.yaml: camera.fx: must be positive, got -1\na.yaml: items[0].type: unknown item type 'nope'");
  }
}

TEST(Problems, EmptyDoesNotThrow) {
  Problems p;
  EXPECT_NO_THROW(p.throwIfAny());
}

TEST(Problems, CheckRangeStatesBothEndsAndTheValue) {
  Problems p;
  EXPECT_TRUE(p.checkRange(0.5, 0, 1, "s.yaml", "x", "m"));
  EXPECT_TRUE(p.checkRange(1, 0, 1, "s.yaml", "x"));
  EXPECT_FALSE(p.checkRange(2e9, 1, 100, "s.yaml", "pile.max_attempts"));
  EXPECT_FALSE(p.checkRange(1e-7, 0.001, 0.02, "s.yaml", "physics.time_step", "s"));
  EXPECT_FALSE(p.checkRange(std::nan(""), 0, 1, "s.yaml", "y"));
  ASSERT_EQ(p.list().size(), 3u);
  EXPECT_EQ(p.list()[0].str(), "s.yaml: pile.max_attempts: must be in [1, 100], got 2000000000");
  EXPECT_EQ(p.list()[1].str(), "s.yaml: physics.time_step: must be in [0.001, 0.02] s, got 1e-07");
  EXPECT_EQ(p.list()[2].field, "y");
}

TEST(InputError, MessageNamesFileFieldAndValue) {
  const InputError e("scene.yaml", "pile.spread", "must be non-negative, got -2");
  EXPECT_STREQ(e.what(), "scene.yaml: pile.spread: must be non-negative, got -2");
}

}  // namespace
}  // namespace singulate
