#include "sim/world/oracle.h"

#include <map>

namespace singulate::sim {

std::vector<int> itemsInPixels(const cv::Mat& labels, const std::vector<int>& pixel_indices,
                               const OracleConfig& config) {
  std::map<int, int> counts;
  const auto* data = labels.ptr<std::uint16_t>(0);
  for (int index : pixel_indices) {
    const int label = data[index];
    if (label != 0) ++counts[label];
  }
  std::vector<int> out;
  for (const auto& [id, n] : counts)
    if (n >= config.min_pixels_per_item) out.push_back(id);
  return out;
}

std::vector<int> itemsLifted(const World& world, const std::vector<ItemState>& before, const OracleConfig& config) {
  std::vector<int> out;
  for (const ItemState& b : before) {
    if (world.item(b.id).X_BM.translation().z() - b.X_BM.translation().z() >= config.lift_rise_m) out.push_back(b.id);
  }
  return out;
}

std::vector<int> itemsInArea(const World& world, const std::vector<Eigen::Vector2d>& slots, const OracleConfig& config) {
  std::vector<int> out;
  if (slots.empty()) return out;
  Eigen::Vector2d lo = slots.front(), hi = slots.front();
  for (const auto& s : slots) {
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  }
  lo.array() -= config.arrangement_margin_m;
  hi.array() += config.arrangement_margin_m;
  for (const ItemState& s : world.items()) {
    const Eigen::Vector3d p = s.X_BM.translation();
    if (p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y() && p.z() > world.tableTop()) {
      out.push_back(s.id);
    }
  }
  return out;
}

std::vector<int> lostItems(const World& world, const ScenarioSpec& spec) {
  std::vector<int> out;
  for (const ItemState& s : world.items()) {
    const Eigen::Vector3d p = s.X_BM.translation();
    const Eigen::Vector2d d = (p.head<2>() - spec.table.centre).cwiseAbs();
    const bool off_table = (d.array() > 0.5 * spec.table.size.array()).any() || p.z() < spec.table.height;
    if (off_table || !spec.workspace.contains(p)) out.push_back(s.id);
  }
  return out;
}

std::pair<int, int> unitHoldingMostOf(const Frame& frame, const perception::SceneState& scene, int item) {
  int best_id = 0, best_count = 0;
  for (const perception::SpatialUnit& u : scene.units) {
    int count = 0;
    for (int i : u.pixel_indices)
      count += frame.labels.at<std::uint16_t>(i / frame.labels.cols, i % frame.labels.cols) == item;
    if (count > best_count) best_id = u.id, best_count = count;
  }
  return {best_id, best_count};
}

}  // namespace singulate::sim
