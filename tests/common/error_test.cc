#include "common/error.h"

#include <gtest/gtest.h>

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

TEST(InputError, MessageNamesFileFieldAndValue) {
  const InputError e("scene.yaml", "pile.spread", "must be non-negative, got -2");
  EXPECT_STREQ(e.what(), "scene.yaml: pile.spread: must be non-negative, got -2");
}

}  // namespace
}  // namespace singulate
