#include "sim/training/training_sequences.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "common/error.h"

namespace singulate::sim {
namespace {

namespace fs = std::filesystem;

std::vector<ScenarioSpec> paperScenarios() {
  std::vector<ScenarioSpec> specs;
  for (const char* name : {"paper_a", "paper_b", "paper_c", "paper_d"}) {
    specs.push_back(loadScenario(fs::path(SINGULATE_SOURCE_DATA_DIR) / "scenarios" / (std::string(name) + ".yaml")));
  }
  return specs;
}

TEST(TrainingSequences, ItemSetIsDisjointFromThePaperScenarios) {
  const std::vector<ScenarioSpec> excluded = paperScenarios();
  const std::vector<std::string> types = trainingItemTypes(ItemLibrary::shipped(), excluded);
  ASSERT_FALSE(types.empty());
  for (const ScenarioSpec& s : excluded) {
    for (const ItemCount& c : s.items) {
      EXPECT_EQ(std::count(types.begin(), types.end(), c.type), 0) << c.type << " is used by " << s.file;
    }
  }
  // Types nobody uses are in, sorted.
  EXPECT_NE(std::find(types.begin(), types.end(), "toy_t"), types.end());
  EXPECT_TRUE(std::is_sorted(types.begin(), types.end()));
}

TEST(TrainingSequences, ExcludingNothingKeepsEveryType) {
  EXPECT_EQ(trainingItemTypes(ItemLibrary::shipped(), {}), ItemLibrary::shipped().names());
}

TEST(TrainingSequences, DefaultsValidateAndBadFieldsAreNamed) {
  TrainingSequenceConfig c;
  c.item_types = {"toy_t"};
  Problems ok;
  c.validate(&ok);
  EXPECT_TRUE(ok.empty());
  c.min_items = 1;
  c.max_pushes = 0;
  c.item_types.clear();
  Problems bad;
  c.validate(&bad);
  std::string all;
  for (const Problem& p : bad.list()) all += p.str() + "\n";
  EXPECT_NE(all.find("--min-items"), std::string::npos) << all;
  EXPECT_NE(all.find("--max-pushes"), std::string::npos) << all;
  EXPECT_NE(all.find("--item-types"), std::string::npos) << all;
}

TEST(TrainingSequences, UnknownItemTypeIsAnInputError) {
  TrainingSequenceConfig c;
  c.item_types = {"unicorn"};
  EXPECT_THROW(generateTrainingSequence(defaultScenario(), decision::InteractionConfig{},
                                        perception::LikelihoodModel(10), c, 1, 0, ItemLibrary::shipped()),
               InputError);
}

}  // namespace
}  // namespace singulate::sim
