// Tests for perception/scene_state: looking units up by id.
#include "perception/scene_state.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace singulate::perception {
namespace {

SceneState twoUnits() {
  SceneState scene;
  scene.units.resize(2);
  scene.units[0].id = 1;
  scene.units[1].id = 2;
  scene.units[1].height_m = 0.04;
  return scene;
}

TEST(SceneState, FindsAUnitByIdOrNothing) {
  const SceneState scene = twoUnits();
  ASSERT_NE(scene.find(2), nullptr);
  EXPECT_EQ(scene.find(2)->height_m, 0.04);
  EXPECT_EQ(scene.find(3), nullptr);
  EXPECT_EQ(SceneState{}.find(1), nullptr);
}

TEST(SceneState, RequireUnitNamesTheIdsThereAre) {
  const SceneState scene = twoUnits();
  EXPECT_EQ(&requireUnit(scene, 1), &scene.units[0]);
  try {
    requireUnit(scene, 5);
    FAIL() << "no error for a missing unit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().front().field, "--target");
    EXPECT_NE(e.problems().front().message.find("[1, 2]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(requireUnit(SceneState{}, 1), InputError);
}

}  // namespace
}  // namespace singulate::perception
