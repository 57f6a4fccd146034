#include "sim/world/scene.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/error.h"
#include "common/paths.h"
#include "common/yaml_fields.h"

namespace singulate::sim {
namespace {
namespace fs = std::filesystem;

std::vector<fs::path> shippedScenarios() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dataPath("scenarios")))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool samePoses(const World& a, const World& b) {
  if (a.itemCount() != b.itemCount()) return false;
  for (int id = 1; id <= a.itemCount(); ++id) {
    if (a.item(id).type != b.item(id).type) return false;
    if (a.item(id).X_BM.matrix() != b.item(id).X_BM.matrix()) return false;  // bit-identical
  }
  return true;
}

class ShippedScenarioPiles : public ::testing::TestWithParam<fs::path> {};

TEST_P(ShippedScenarioPiles, TwentySeedsSettleWithEveryItemAtRestOnTheTable) {
  const ScenarioSpec spec = loadScenario(GetParam());
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    auto scene = Scene::build(spec, seed, ItemLibrary::shipped());
    const World& world = scene->world();
    ASSERT_EQ(world.itemCount(), spec.itemCount());
    EXPECT_EQ(Scene::checkPile(world, spec), "") << "seed " << seed;
    for (const ItemState& s : world.items()) {
      EXPECT_TRUE(s.sleeping || (s.v_B.norm() <= spec.pile.rest_linear_speed &&
                                 s.w_B.norm() <= spec.pile.rest_angular_speed))
          << "seed " << seed << " item " << s.id;
      EXPECT_GT(s.X_BM.translation().z(), spec.table.height) << "seed " << seed << " item " << s.id;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ShippedScenarioPiles, ::testing::ValuesIn(shippedScenarios()),
                         [](const auto& info) { return info.param.stem().string(); });

TEST(Scene, SameSeedGivesBitIdenticalPoses) {
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_a.yaml"));
  auto a = Scene::build(spec, 5, ItemLibrary::shipped());
  auto b = Scene::build(spec, 5, ItemLibrary::shipped());
  EXPECT_TRUE(samePoses(a->world(), b->world()));
}

TEST(Scene, DifferentSeedsGiveDifferentPiles) {
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_a.yaml"));
  auto a = Scene::build(spec, 5, ItemLibrary::shipped());
  auto b = Scene::build(spec, 6, ItemLibrary::shipped());
  EXPECT_FALSE(samePoses(a->world(), b->world()));
}

ScenarioSpec parse(const std::string& yaml) {
  Problems p;
  ScenarioSpec s = parseScenario(parseYaml(yaml, "inline.yaml"), "inline.yaml", &p);
  p.throwIfAny();
  return s;
}

TEST(Scene, UnknownItemTypeNamesTheField) {
  try {
    Scene::build(parse("items: [{type: unicorn, count: 1}]\n"), 1, ItemLibrary::shipped());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("items[0].type"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("unicorn"), std::string::npos);
  }
}

TEST(Scene, AnImpossiblePileIsRejectedAfterMaxAttempts) {
  // A pile at the table's corner with a huge spread: items always fall off.
  const ScenarioSpec spec = parse(
      "items: [{type: can_checker, count: 6}]\n"
      "pile: {centre: [1.14, 0.49], spread: 0.3, max_attempts: 2, settle_time_max: 3}\n");
  try {
    Scene::build(spec, 1, ItemLibrary::shipped());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pile"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("2 attempts"), std::string::npos);
  }
}

TEST(Scene, RejectedPilesAreRegeneratedFromTheNextSubSeed) {
  // A pile near the edge: some seeds lose an item and are regenerated.
  const ScenarioSpec spec = parse(
      "items: [{type: box_checker, count: 4}]\n"
      "pile: {centre: [0.385, -0.1], spread: 0.03, max_attempts: 20}\n");
  int regenerated = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    auto scene = Scene::build(spec, seed, ItemLibrary::shipped());
    EXPECT_EQ(Scene::checkPile(scene->world(), spec), "");
    EXPECT_EQ(scene->pileReport().rejections.size(), static_cast<std::size_t>(scene->pileReport().attempts - 1));
    regenerated += scene->pileReport().attempts > 1;
  }
  EXPECT_GT(regenerated, 0);
}

TEST(Scene, APileWithAnItemBeyondTheArmsReachIsRegeneratedUntilEveryItemIsWithinIt) {
  // Items at the far side of a pile 17 cm beyond the usual centre are out of the arm's
  // top-down reach (x ~ 0.77 m and more): those piles are regenerated.
  const ScenarioSpec spec = parse(
      "items: [{type: box_checker, count: 3}]\n"
      "pile: {centre: [0.74, -0.15], spread: 0.05, max_attempts: 20}\n");
  auto scene = Scene::build(spec, 1, ItemLibrary::shipped());
  const ArmKinematics arm(scene->robotModel(), kPr2ArmBaseLink, kPr2ToolLink);
  EXPECT_EQ(Scene::checkReach(scene->world(), arm), "");
  int reach_rejections = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    auto s = Scene::build(spec, seed, ItemLibrary::shipped());
    for (const std::string& why : s->pileReport().rejections) {
      reach_rejections += why.find("beyond the arm's top-down reach") != std::string::npos;
    }
  }
  EXPECT_GT(reach_rejections, 0);

  // Without the requirement, the same seeds keep piles the arm cannot clear.
  ScenarioSpec anywhere = spec;
  anywhere.pile.require_reachable = false;
  int unreachable = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    auto s = Scene::build(anywhere, seed, ItemLibrary::shipped());
    unreachable += !Scene::checkReach(s->world(), arm).empty();
  }
  EXPECT_GT(unreachable, 0);
}

TEST(Scene, AnUnreachablePileCentreFailsNamingTheReach) {
  const ScenarioSpec spec = parse(
      "items: [{type: box_checker, count: 1}]\n"
      "pile: {centre: [0.95, -0.15], spread: 0.01, max_attempts: 2}\n");
  try {
    Scene::build(spec, 1, ItemLibrary::shipped());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("beyond the arm's top-down reach at (0.9"), std::string::npos) << e.what();
  }
}

// Items kept awake (sleeping off) on settled paper_b piles for 15 s: with friction anchors static
// friction holds them; without, items leaning on others slide. On these two piles the largest
// creep stays under a millimetre with anchors and exceeds 4 mm without.
TEST(Scene, AnAwakePileHoldsStillWithFrictionAnchors) {
  auto creep_m = [](bool anchors) {
    ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_b.yaml"));
    spec.physics.friction_anchors = anchors;
    spec.physics.sleep_linear_speed = 0.0;  // never asleep, as while the arm touches the pile
    spec.physics.sleep_angular_speed = 0.0;
    double worst = 0;
    for (std::uint64_t seed : {6, 8}) {
      auto scene = Scene::build(spec, seed, ItemLibrary::shipped());
      World& world = scene->world();
      const std::vector<ItemState> settled = world.items();
      world.step(15 * 240);
      for (const ItemState& s : world.items())
        worst = std::max(worst, (s.X_BM.translation() - settled[s.id - 1].X_BM.translation()).norm());
    }
    return worst;
  };
  EXPECT_LT(creep_m(true), 0.001);
  EXPECT_GT(creep_m(false), 0.004);  // the test can tell
}

// paper_b seed 5 settles 4-5 cm from the tucked right arm. Bullet joins the items to the arm's
// always-awake island while their broadphase boxes (padded 5 cm) overlap, so none would ever sleep.
TEST(Scene, ASettledPileBesideTheArmFallsAsleep) {
  auto asleep = [](bool islands_by_contact, bool lock_unused_joints) {
    ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_b.yaml"));
    spec.physics.islands_by_contact = islands_by_contact;
    spec.robot.lock_unused_joints = lock_unused_joints;
    auto scene = Scene::build(spec, 5, ItemLibrary::shipped());
    World& world = scene->world();
    for (const ItemState& s : world.items()) world.setItemPose(s.id, s.X_BM);  // wakes the item
    world.step(5 * 240);
    int n = 0;
    for (const ItemState& s : world.items()) n += s.sleeping;
    return n;
  };
  EXPECT_EQ(asleep(true, false), 12);
  EXPECT_EQ(asleep(true, true), 12);
  EXPECT_EQ(asleep(false, false), 0);  // the test can tell
}

}  // namespace
}  // namespace singulate::sim
