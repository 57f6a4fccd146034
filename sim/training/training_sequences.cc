#include "sim/training/training_sequences.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <set>

#include "common/random.h"
#include "perception/push_evaluation.h"
#include "perception/segmentation.h"
#include "planning/push_planner.h"
#include "sim/pr2/simulated_pr2.h"
#include "sim/scenario/scenario.h"
#include "sim/world/oracle.h"
#include "sim/world/scene.h"

namespace singulate::sim {
namespace {

using perception::PileLabel;
using perception::SceneState;

// Seed streams of a sequence (see the header).
constexpr std::uint64_t kCompositionStream = 1;
constexpr std::uint64_t kPileStreamBase = 100;
constexpr std::uint64_t kNoiseStream = 1000;
constexpr std::uint64_t kPerceptionStream = 2000;

// Which of the pile's items each unit of a scene holds (ground truth from the label image).
std::vector<std::vector<int>> itemsPerUnit(const Frame& frame, const SceneState& scene) {
  std::vector<std::vector<int>> out;
  for (const perception::SpatialUnit& u : scene.units) out.push_back(itemsInPixels(frame.labels, u.pixel_indices));
  return out;
}

// Why the first observation is not one spatial unit holding every item, or "" when it is.
std::string checkOneUnit(const Frame& frame, const perception::SegmentationResult& seg, int item_count) {
  if (seg.status != perception::SegmentationStatus::kOk) return "segmentation failed: " + seg.reason;
  if (seg.scene.units.size() != 1) return fmt::format("{} spatial units, not 1", seg.scene.units.size());
  const std::vector<int> held = itemsInPixels(frame.labels, seg.scene.units[0].pixel_indices);
  if (static_cast<int>(held.size()) != item_count) {
    return fmt::format("the unit shows {} of the {} items", held.size(), item_count);
  }
  return "";
}

// The pushes of an accepted pile (see the header), appended to out->pushes.
void pushSequence(Scene& scene, SimulatedPr2& robot, RandomGenerator& rng, Frame before,
                  perception::SegmentationResult seg_before, const decision::InteractionConfig& config,
                  const perception::LikelihoodModel& model, const ScenarioSpec& spec, TrainingSequence* out);

}  // namespace

void TrainingSequenceConfig::validate(Problems* p) const {
  // Items bound each pile (as a scenario's total does), pushes each sequence.
  p->checkRange(min_items, 2, kMaxPileItems, "<cli>", "--min-items");
  p->check(max_items >= min_items && max_items <= kMaxPileItems, "<cli>", "--max-items",
           fmt::format("must be in [--min-items = {}, {}], got {}", min_items, kMaxPileItems, max_items));
  p->checkRange(min_pushes, 1, 100, "<cli>", "--min-pushes");
  p->check(max_pushes >= min_pushes && max_pushes <= 100, "<cli>", "--max-pushes",
           fmt::format("must be in [--min-pushes = {}, 100], got {}", min_pushes, max_pushes));
  p->check(max_pile_attempts >= 1, "<cli>", "--max-pile-attempts",
           fmt::format("must be at least 1, got {}", max_pile_attempts));
  p->check(pile_spread_m > 0 && pile_spread_m <= 0.1, "<cli>", "--pile-spread",
           fmt::format("must be in (0, 0.1] m, got {}", pile_spread_m));
  p->check(!item_types.empty(), "<cli>", "--item-types", "the training item set is empty");
}

std::vector<std::string> trainingItemTypes(const ItemLibrary& library, const std::vector<ScenarioSpec>& excluded) {
  std::set<std::string> used;
  for (const ScenarioSpec& s : excluded) {
    for (const ItemCount& c : s.items) used.insert(c.type);
  }
  std::vector<std::string> out;
  for (const std::string& name : library.names()) {
    if (!used.count(name)) out.push_back(name);
  }
  return out;
}

TrainingSequence generateTrainingSequence(const ScenarioSpec& base, const decision::InteractionConfig& config,
                                          const perception::LikelihoodModel& model,
                                          const TrainingSequenceConfig& training, std::uint64_t seed, int index,
                                          ItemLibrary& library) {
  Problems problems;
  training.validate(&problems);
  for (const std::string& type : training.item_types) {
    problems.check(library.has(type), "<cli>", "--item-types", fmt::format("unknown item type '{}'", type));
  }
  problems.throwIfAny();

  // Label, composition and push count of the sequence.
  const std::uint64_t seed_i = deriveSeed(seed, static_cast<std::uint64_t>(index));
  TrainingSequence seq;
  seq.index = index;
  seq.label = index % 2 == 0 ? PileLabel::kSingle : PileLabel::kMultiple;
  RandomGenerator composition(deriveSeed(seed_i, kCompositionStream));
  const int n_items =
      seq.label == PileLabel::kSingle ? 1 : static_cast<int>(composition.uniformInt(training.min_items, training.max_items));
  const auto n_types = static_cast<std::int64_t>(training.item_types.size());
  for (int k = 0; k < n_items; ++k) {
    seq.items.push_back(training.item_types[static_cast<std::size_t>(composition.uniformInt(0, n_types - 1))]);
  }
  seq.pushes_planned = static_cast<int>(composition.uniformInt(training.min_pushes, training.max_pushes));
  const std::string joined_types = fmt::format("{}", fmt::join(seq.items, "+"));

  ScenarioSpec spec = base;
  spec.name = fmt::format("train_{}", index);
  spec.items.clear();
  std::map<std::string, int> counts;
  for (const std::string& t : seq.items) ++counts[t];
  for (const auto& [type, count] : counts) spec.items.push_back({type, count});
  spec.pile.spread = training.pile_spread_m;

  // Piles until one is a single spatial unit holding every item.
  for (int attempt = 0; attempt < training.max_pile_attempts; ++attempt) {
    const std::uint64_t pile_seed = deriveSeed(seed_i, kPileStreamBase + static_cast<std::uint64_t>(attempt));
    seq.pile_attempts = attempt + 1;
    std::unique_ptr<Scene> scene;
    try {
      scene = Scene::build(spec, pile_seed, library);
    } catch (const SimulationError& e) {
      spdlog::warn("sequence {}: pile attempt {} blew up: {}", index, attempt, e.what());
      continue;
    } catch (const InputError& e) {
      // No pile could be placed from this seed: the next sub-seed is another try.
      spdlog::debug("sequence {}: pile attempt {} rejected: {}", index, attempt, e.what());
      continue;
    }
    SimulatedPr2 robot(*scene, scene->spec().manipulation, deriveSeed(pile_seed, kNoiseStream));
    RandomGenerator rng(deriveSeed(pile_seed, kPerceptionStream));
    Frame before = robot.observe();
    perception::SegmentationResult seg_before = perception::segmentScene(before, config.perception.segmentation, rng);
    const std::string not_one = checkOneUnit(before, seg_before, n_items);
    if (!not_one.empty()) {
      spdlog::debug("sequence {}: pile attempt {} rejected: {}", index, attempt, not_one);
      continue;
    }
    seq.pile_seed = pile_seed;
    try {
      pushSequence(*scene, robot, rng, before, std::move(seg_before), config, model, spec, &seq);
    } catch (const SimulationError& e) {
      // A blow-up ends the sequence; the pushes recorded before it stand.
      seq.end_reason = std::string("simulation error: ") + e.what();
      spdlog::warn("sequence {}: {}", index, seq.end_reason);
    }
    return seq;
  }
  seq.skipped = true;
  seq.end_reason = fmt::format("no pile formed one spatial unit with every item in {} attempts", training.max_pile_attempts);
  return seq;
}

namespace {

void pushSequence(Scene& scene_ref, SimulatedPr2& robot, RandomGenerator& rng, Frame before,
                  perception::SegmentationResult seg_before, const decision::InteractionConfig& config,
                  const perception::LikelihoodModel& model, const ScenarioSpec& spec, TrainingSequence* out) {
  TrainingSequence& seq = *out;
  Scene* scene = &scene_ref;
  const int index = seq.index;

    // The pushes. A segment is a run of pushes on one target unit; target_items are the
    // pile's items that unit held when the segment began (ground truth).
    std::map<int, std::string> type_of;
    for (const ItemState& item : scene->world().items()) type_of[item.id] = item.type;
    int target = seg_before.scene.units[0].id;
    std::vector<int> target_items = itemsInPixels(before.labels, seg_before.scene.units[0].pixel_indices);
    int segment = 0;
    std::vector<Eigen::Vector3d> earlier_directions_B;
    for (int k = 1; k <= seq.pushes_planned; ++k) {
      seq.segments = segment + 1;
      const planning::PushPlanResult plan = planning::planPush(seg_before.scene, target, config.push, earlier_directions_B);
      if (plan.status != planning::PlanStatus::kOk) {
        seq.end_reason = "no feasible push: " + plan.reason;
        return;
      }
      earlier_directions_B.push_back(plan.plan.direction_B);
      robot.push(plan.plan);
      Frame after = robot.observe();
      perception::SegmentationResult seg_after = perception::segmentScene(after, config.perception.segmentation, rng);
      if (seg_after.status != perception::SegmentationStatus::kOk) {
        seq.end_reason = "segmentation failed after push " + std::to_string(k) + ": " + seg_after.reason;
        return;
      }
      const perception::PushEvaluation e =
          perception::evaluatePush(before, seg_before.scene, after, seg_after.scene, target,
                                   config.perception.push_evaluation, model, rng, plan.plan.expectedShift_B());

      // Ground truth: over how many units of the after frame the target's items are spread.
      const std::vector<std::vector<int>> held = itemsPerUnit(after, seg_after.scene);
      int true_units = 0, target_unit = 0;
      std::size_t most = 0;
      for (std::size_t u = 0; u < held.size(); ++u) {
        std::size_t n = 0;
        for (int id : held[u]) n += std::count(target_items.begin(), target_items.end(), id);
        if (n == 0) continue;
        ++true_units;
        if (n > most) {
          most = n;
          target_unit = seg_after.scene.units[u].id;
        }
      }

      perception::TrainingPush row;
      row.sequence = index;
      row.segment = segment;
      row.label = target_items.size() == 1 ? PileLabel::kSingle : PileLabel::kMultiple;
      row.items = static_cast<int>(target_items.size());
      std::vector<std::string> types;
      for (int id : target_items) types.push_back(type_of[id]);
      row.item_types = fmt::format("{}", fmt::join(types, "+"));
      row.push = k;
      row.perceived = perception::toString(e.outcome);
      row.true_units = true_units;
      row.levels_step_m = e.target_levels.step_m;
      const bool separated = target_items.size() > 1 && true_units >= 2;
      row.outcome = separated ? "topology_change" : row.perceived;
      if (e.best_candidate >= 0) {
        row.translation_m = e.translation_m;
        row.rotation_deg = e.rotation_deg;
        row.score = e.best_score;
        row.tight_score = e.tight_score;
        row.split_gain = e.split_gain;
        row.motion_class = perception::toString(model.classify(e.translation_m, e.rotation_deg));
      }
      seq.pushes.push_back(row);

      if (!lostItems(scene->world(), spec).empty()) {
        seq.end_reason = fmt::format("an item was lost at push {}", k);
        return;
      }
      if (row.outcome == "topology_change") {
        // The run on this target ends (the core resets its evidence here too); the next
        // segment pushes the unit of the after frame that holds the most of the pile.
        ++segment;
        ++seq.topology_changes;
        target_unit = 0;
        most = 0;
        for (std::size_t u = 0; u < held.size(); ++u) {
          if (held[u].size() > most) {
            most = held[u].size();
            target_unit = seg_after.scene.units[u].id;
            target_items = held[u];
          }
        }
        earlier_directions_B.clear();
      }
      if (target_unit == 0) {
        seq.end_reason = fmt::format("the pile is not seen after push {}", k);
        return;
      }
      target = target_unit;
      before = std::move(after);
      seg_before = std::move(seg_after);
    }
    seq.segments = segment + 1;
    seq.end_reason = "all pushes done";
}

}  // namespace

}  // namespace singulate::sim
