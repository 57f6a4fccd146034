#include "sim/objects/item_type.h"

#include <fmt/format.h>

#include <algorithm>

#include "common/paths.h"
#include "common/yaml_fields.h"

namespace singulate::sim {

bool ItemType::hasTag(const std::string& tag) const {
  return std::find(tags.begin(), tags.end(), tag) != tags.end();
}

ItemType loadItemType(const std::filesystem::path& item_yaml, const std::string& name) {
  const std::string file = item_yaml.string();
  const YAML::Node root = loadYamlFile(file);
  Problems problems;
  YamlFields y(root, file, "", &problems);
  ItemType item;
  item.name = name;
  std::string mesh, collision = "convex_hull";
  y.read("mesh", &mesh);
  y.read("collision", &collision);
  y.read("mass", &item.mass);
  y.read("friction", &item.friction);
  y.read("restitution", &item.restitution);
  y.read("rolling_friction", &item.rolling_friction);
  y.read("tags", &item.tags);
  y.finish();
  problems.check(!mesh.empty(), file, "mesh", "is required (the mesh file name)");
  problems.check(item.mass > 0 && item.mass <= 10, file, "mass",
                 fmt::format("must be in (0, 10] kg, got {}", item.mass));
  problems.check(item.friction >= 0 && item.friction <= 10, file, "friction",
                 fmt::format("must be in [0, 10], got {}", item.friction));
  problems.check(item.restitution >= 0 && item.restitution <= 1, file, "restitution",
                 fmt::format("must be in [0, 1], got {}", item.restitution));
  problems.check(item.rolling_friction >= 0 && item.rolling_friction <= 1, file, "rolling_friction",
                 fmt::format("must be in [0, 1], got {}", item.rolling_friction));
  if (collision == "convex_hull") {
    item.collision = ItemType::Collision::kConvexHull;
  } else if (collision == "convex_parts") {
    item.collision = ItemType::Collision::kConvexParts;
  } else {
    problems.add(file, "collision", "must be convex_hull or convex_parts, got '" + collision + "'");
  }
  problems.throwIfAny();

  item.parts = loadMeshFile(item_yaml.parent_path() / mesh);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const TriMesh& part : item.parts) {
    const auto [plo, phi] = part.bounds();
    lo = lo.cwiseMin(plo);
    hi = hi.cwiseMax(phi);
    for (const auto& p : part.positions) item.bounding_radius = std::max(item.bounding_radius, double(p.norm()));
  }
  item.extents = (hi - lo).cast<double>();
  // The library is for table-top items: reject meshes in the wrong units.
  if (!item.extents.allFinite() || item.extents.maxCoeff() > 0.5 || item.extents.minCoeff() < 0.002) {
    throw InputError((item_yaml.parent_path() / mesh).string(), "",
                     fmt::format("mesh size {:.3f} x {:.3f} x {:.3f} m is not a table-top item (every side in [0.002, "
                                 "0.5] m: units must be metres)",
                                 item.extents.x(), item.extents.y(), item.extents.z()));
  }
  return item;
}

ItemLibrary::ItemLibrary(std::filesystem::path root) : root_(std::move(root)) {}

ItemLibrary& ItemLibrary::shipped() {
  static ItemLibrary library(dataPath("assets/objects"));
  return library;
}

bool ItemLibrary::has(const std::string& name) const {
  if (name.empty() || name.size() > 64 || name.find('/') != std::string::npos || name == "." || name == "..")
    return false;
  std::error_code ec;
  return std::filesystem::is_regular_file(root_ / name / "item.yaml", ec);
}

std::vector<std::string> ItemLibrary::names() const {
  std::vector<std::string> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(root_, ec)) return out;
  for (const auto& entry : std::filesystem::directory_iterator(root_, ec)) {
    if (std::filesystem::is_regular_file(entry.path() / "item.yaml", ec))
      out.push_back(entry.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

const ItemType& ItemLibrary::get(const std::string& name) {
  if (auto it = cache_.find(name); it != cache_.end()) return *it->second;
  if (!has(name)) {
    throw InputError(root_.string(), "", "no item type '" + name + "' (no " + name + "/item.yaml in the library)");
  }
  auto item = std::make_unique<ItemType>(loadItemType(root_ / name / "item.yaml", name));
  return *cache_.emplace(name, std::move(item)).first->second;
}

}  // namespace singulate::sim
