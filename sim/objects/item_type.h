#pragma once
// Item types of the object library: a mesh (with texture or colours) and the
// physical properties a pile needs. Each type is a folder assets/objects/<name>/
// holding item.yaml and the mesh it names.
//
// item.yaml:
//   mesh: mesh.obj            # relative to the folder; OBJ or PLY, metres
//   collision: convex_hull    # or convex_parts: one convex hull per mesh part
//   mass: 0.1                 # kg
//   friction: 0.6
//   restitution: 0.1
//   rolling_friction: 0.0005  # metres (Bullet's rolling-resistance length)
//   tags: [textured, box]

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/geometry/mesh.h"

namespace singulate::sim {

struct ItemType {
  enum class Collision { kConvexHull, kConvexParts };
  std::string name;
  std::vector<TriMesh> parts;  ///< render and collision geometry, mesh frame M (body frame), metres
  Collision collision = Collision::kConvexHull;
  double mass = 0.1;               ///< kg
  double friction = 0.6;
  double restitution = 0.1;
  double rolling_friction = 0.0005;
  std::vector<std::string> tags;
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();  ///< bounding-box size, metres
  double bounding_radius = 0.0;                       ///< metres, from the mesh origin

  bool hasTag(const std::string& tag) const;
};

/// Loads item types by name from a folder of item folders, caching each.
class ItemLibrary {
 public:
  explicit ItemLibrary(std::filesystem::path root);
  /// The library shipped in assets/objects/.
  static ItemLibrary& shipped();

  /// Throws InputError naming the item.yaml (or the library folder) on any problem.
  const ItemType& get(const std::string& name);
  bool has(const std::string& name) const;
  /// Every item type in the folder, sorted by name.
  std::vector<std::string> names() const;
  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
  std::map<std::string, std::unique_ptr<ItemType>> cache_;
};

/// Loads one item type from its item.yaml (exposed for tests).
ItemType loadItemType(const std::filesystem::path& item_yaml, const std::string& name);

}  // namespace singulate::sim
