#pragma once
// Training sequences for the likelihood model (paper Sec. V-D): a pile of one item
// (label single) or of 2-6 items forming one spatial unit (label multiple), pushed 5-12
// times with the core's push planner, each push evaluated by the core's perception and
// labelled from ground truth. The rows are perception::TrainingPush (pushes.csv).
//
// A sequence, from (seed, index):
//   seed_i = deriveSeed(seed, index); even indices are single piles, odd ones multiple.
//   Composition and push count from RandomGenerator(deriveSeed(seed_i, 1)): the item
//   count uniform in [min_items, max_items], each item's type uniform over item_types
//   (repeats allowed), the push count uniform in [min_pushes, max_pushes].
//   Pile attempt a is built with Scene::build(spec, deriveSeed(seed_i, 100 + a)); it is
//   accepted when the first observation segments into exactly one spatial unit that
//   holds every item (ground truth); else the next attempt (the next sub-seed).
//   Kinect noise deriveSeed(pile_seed, 1000), perception deriveSeed(pile_seed, 2000).
//   Each push: plan on the target unit (avoiding the directions of the segment's
//   earlier pushes, so the pile is pushed about instead of along one line off the
//   table), execute, observe, segment, evaluatePush, and label from ground truth. A
//   topology change (perceived, or the target's items seen spread over several units)
//   ends a segment, as it resets the core's evidence; the next segment pushes the unit
//   holding the most items, labelled by its own items (so separated piles also give
//   single-item runs with neighbours). The sequence ends early when no push is
//   feasible, an item is lost or the pile is no longer seen.
//
// Frames: base frame B, metres.

#include <cstdint>
#include <string>
#include <vector>

#include "decision/episode_config.h"
#include "perception/likelihood_model.h"
#include "perception/training_data.h"
#include "sim/objects/item_type.h"
#include "sim/scenario/scenario.h"

namespace singulate::sim {

struct TrainingSequenceConfig {
  int min_items = 2;    ///< multiple piles: fewest items
  int max_items = 6;    ///< multiple piles: most items
  int min_pushes = 5;   ///< pushes per sequence, fewest
  int max_pushes = 12;  ///< pushes per sequence, most
  int max_pile_attempts = 12;  ///< piles tried per sequence before it is skipped
  /// Spawn disc radius. Much tighter than a scenario's 5 cm: dropped items still slide
  /// apart, and at 3 cm most 4-6 item piles never came out as one unit in 20 attempts.
  double pile_spread_m = 0.01;
  std::vector<std::string> item_types;  ///< the training item set; must not be empty

  /// Appends a problem per invalid field ("<cli>" fields named like the flags).
  void validate(Problems* problems) const;
};

/// One generated sequence.
struct TrainingSequence {
  int index = 0;
  perception::PileLabel label = perception::PileLabel::kSingle;
  std::vector<std::string> items;  ///< type of each item, spawn order
  int pushes_planned = 0;
  int pile_attempts = 0;            ///< piles built, the accepted one included
  std::uint64_t pile_seed = 0;      ///< the accepted pile's seed (0 when skipped)
  bool skipped = false;             ///< no acceptable pile in max_pile_attempts
  std::string end_reason;           ///< why the sequence ended (or was skipped)
  int segments = 0;                 ///< runs of pushes on one target (topology changes + 1)
  int topology_changes = 0;
  std::vector<perception::TrainingPush> pushes;  ///< one row per executed push
};

/// Item types of `library` that none of `excluded` uses, sorted by name (the training
/// item set disjoint from the evaluation scenarios', as in the paper).
std::vector<std::string> trainingItemTypes(const ItemLibrary& library, const std::vector<ScenarioSpec>& excluded);

/// Generates sequence `index` of the training set with seed `seed` on a copy of `base`
/// (table, robot, camera, physics; its items and seed are replaced). Uses `config` for
/// segmentation, push planning and push evaluation, and `model` only for the motion split
/// of the recorded class. Deterministic in (base, config, model, training, seed, index).
/// Throws InputError for a bad TrainingSequenceConfig or an unknown item type;
/// SimulationError propagates.
TrainingSequence generateTrainingSequence(const ScenarioSpec& base, const decision::InteractionConfig& config,
                                          const perception::LikelihoodModel& model,
                                          const TrainingSequenceConfig& training, std::uint64_t seed, int index,
                                          ItemLibrary& library);

}  // namespace singulate::sim
