#include "metrics/table2.h"

#include <fmt/format.h>

#include <cmath>

#include "common/error.h"
#include "metrics/json_members.h"

namespace singulate::metrics {

double safeRatio(double x, double y) { return y == 0.0 ? 0.0 : x / y; }

Table2Row computeTable2Row(const EpisodeGroundTruth& t, double perception_time_per_observation_s) {
  // Contracts: counts and times are never negative.
  Problems problems;
  const std::string src = "<ground truth>";
  problems.check(t.actual_items >= 0, src, "actual_items", fmt::format("must not be negative, got {}", t.actual_items));
  problems.check(t.items_lost >= 0, src, "items_lost", fmt::format("must not be negative, got {}", t.items_lost));
  problems.check(t.counted >= 0, src, "counted", fmt::format("must not be negative, got {}", t.counted));
  problems.check(t.pushes >= 0, src, "pushes", fmt::format("must not be negative, got {}", t.pushes));
  problems.check(t.observations >= 0, src, "observations", fmt::format("must not be negative, got {}", t.observations));
  problems.check(std::isfinite(t.robot_clock_s) && t.robot_clock_s >= 0, src, "robot_clock_s",
                 fmt::format("must be finite and not negative, got {}", t.robot_clock_s));
  problems.check(std::isfinite(perception_time_per_observation_s) && perception_time_per_observation_s >= 0, src,
                 "perception_time_per_observation_s",
                 fmt::format("must be finite and not negative, got {}", perception_time_per_observation_s));
  problems.throwIfAny();

  Table2Row r;
  // Item and action counts.
  r.actual = t.actual_items;
  r.counted = t.counted;
  r.grasp_attempts = static_cast<int>(t.grasps.size());
  r.pushes = t.pushes;
  // Outcome histogram.
  for (GraspOutcome g : t.grasps) {
    switch (g) {
      case GraspOutcome::kSingle:
        ++r.single;
        break;
      case GraspOutcome::kLucky:
        ++r.lucky;
        break;
      case GraspOutcome::kCluttered:
        ++r.cluttered;
        break;
      case GraspOutcome::kMultiple:
        ++r.multiple;
        break;
      case GraspOutcome::kEmptySingle:
        ++r.empty_single;
        break;
      case GraspOutcome::kEmptyMultiple:
        ++r.empty_multiple;
        break;
    }
  }
  r.lost = t.items_lost;
  r.robot_clock_s = t.robot_clock_s;
  r.observations = t.observations;
  r.perception_time_per_observation_s = perception_time_per_observation_s;
  r.robot_time_s = t.robot_clock_s + t.observations * perception_time_per_observation_s;
  fillTable2Ratios(&r);
  return r;
}

void fillTable2Ratios(Table2Row* r) {
  r->count_accuracy = safeRatio(r->counted, r->actual);
  r->single_per_attempt = safeRatio(r->single, r->grasp_attempts);
  r->single_plus_lucky_per_attempt = safeRatio(r->single + r->lucky, r->grasp_attempts);
  r->grasps_per_counted = safeRatio(r->grasp_attempts, r->counted);
  r->pushes_per_counted = safeRatio(r->pushes, r->counted);
  r->minutes_per_counted = safeRatio(r->robot_time_s / 60.0, r->counted);
}

Table2Row table2FromSummary(const nlohmann::json& summary, const std::string& file, const std::string& where) {
  const nlohmann::json& t = member(summary, "table2", file, where + ": summary.table2");
  const auto count = [&](const char* key) { return intMember(t, key, file, where + ": summary.table2." + key); };
  Table2Row r;
  r.actual = count("actual");
  r.counted = count("counted");
  r.grasp_attempts = count("grasp_attempts");
  r.pushes = count("pushes");
  r.single = count("single");
  r.lucky = count("lucky");
  r.cluttered = count("cluttered");
  r.multiple = count("multiple");
  r.empty_single = count("empty_single");
  r.empty_multiple = count("empty_multiple");
  r.lost = count("lost");
  r.robot_time_s = numberMember(t, "robot_time_s", file, where + ": summary.table2.robot_time_s");
  fillTable2Ratios(&r);
  return r;
}

nlohmann::ordered_json toJson(const Table2Row& r) {
  nlohmann::ordered_json j;
  j["actual"] = r.actual;
  j["counted"] = r.counted;
  j["count_accuracy"] = r.count_accuracy;
  j["grasp_attempts"] = r.grasp_attempts;
  j["pushes"] = r.pushes;
  j["single"] = r.single;
  j["lucky"] = r.lucky;
  j["cluttered"] = r.cluttered;
  j["multiple"] = r.multiple;
  j["empty_single"] = r.empty_single;
  j["empty_multiple"] = r.empty_multiple;
  j["lost"] = r.lost;
  j["single_per_attempt"] = r.single_per_attempt;
  j["single_plus_lucky_per_attempt"] = r.single_plus_lucky_per_attempt;
  j["grasps_per_counted"] = r.grasps_per_counted;
  j["pushes_per_counted"] = r.pushes_per_counted;
  j["minutes_per_counted"] = r.minutes_per_counted;
  j["robot_clock_s"] = r.robot_clock_s;
  j["observations"] = r.observations;
  j["perception_time_per_observation_s"] = r.perception_time_per_observation_s;
  j["robot_time_s"] = r.robot_time_s;
  return j;
}

std::string table2CsvHeader() {
  return "actual,counted,count_accuracy,grasp_attempts,pushes,single,lucky,cluttered,multiple,empty_single,"
         "empty_multiple,lost,single_per_attempt,single_plus_lucky_per_attempt,grasps_per_counted,pushes_per_counted,"
         "minutes_per_counted";
}

std::string toCsvLine(const Table2Row& r) {
  return fmt::format("{},{},{:.2f},{},{},{},{},{},{},{},{},{},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f}", r.actual, r.counted,
                     r.count_accuracy, r.grasp_attempts, r.pushes, r.single, r.lucky, r.cluttered, r.multiple,
                     r.empty_single, r.empty_multiple, r.lost, r.single_per_attempt, r.single_plus_lucky_per_attempt,
                     r.grasps_per_counted, r.pushes_per_counted, r.minutes_per_counted);
}

}  // namespace singulate::metrics
