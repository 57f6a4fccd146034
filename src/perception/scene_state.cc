#include "perception/scene_state.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/error.h"

namespace singulate::perception {

const SpatialUnit* SceneState::find(int id) const {
  for (const SpatialUnit& u : units) {
    if (u.id == id) return &u;
  }
  return nullptr;
}

const SpatialUnit& requireUnit(const SceneState& scene, int target_id) {
  if (const SpatialUnit* unit = scene.find(target_id)) return *unit;
  std::vector<int> ids;
  for (const SpatialUnit& u : scene.units) ids.push_back(u.id);
  throw InputError("<cli>", "--target",
                   ids.empty() ? fmt::format("no unit with id {}: the before scene has no units", target_id)
                               : fmt::format("no unit with id {}; the before scene has units {}", target_id, ids));
}

}  // namespace singulate::perception
