#pragma once
// Triangle meshes shared by collision (Bullet) and rendering (OSMesa).
// Vertices are in the mesh's own frame M, metres.

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace singulate::sim {

struct TriMesh {
  std::vector<Eigen::Vector3f> positions;  ///< (n) vertex positions, metres, frame M
  std::vector<Eigen::Vector3f> normals;    ///< (n) unit vertex normals, frame M
  std::vector<Eigen::Vector2f> uvs;        ///< (n) texture coordinates, or empty
  std::vector<Eigen::Vector3f> colours;    ///< (n) per-vertex RGB in [0, 1], or empty (use `colour`)
  std::vector<std::uint32_t> indices;      ///< (3 * triangles) counter-clockwise seen from outside
  Eigen::Vector3f colour{0.7f, 0.7f, 0.7f};  ///< base RGB in [0, 1], multiplied with the texture
  cv::Mat texture;                           ///< CV_8UC3 BGR image, or empty

  std::size_t triangleCount() const { return indices.size() / 3; }
  /// Axis-aligned bounds (min, max) of the vertices in frame M.
  std::pair<Eigen::Vector3f, Eigen::Vector3f> bounds() const;
};

/// A mesh file is read as one TriMesh per part (assimp mesh); materials give colour and texture.
/// `scale` multiplies positions. Throws InputError naming the file on any problem.
std::vector<TriMesh> loadMeshFile(const std::filesystem::path& path, double scale = 1.0);

/// Closed primitive meshes centred on the origin of frame M (URDF conventions:
/// a cylinder's axis is z).
TriMesh makeBoxMesh(const Eigen::Vector3d& size);
TriMesh makeCylinderMesh(double radius, double length, int segments = 24);
TriMesh makeSphereMesh(double radius, int segments = 16);

}  // namespace singulate::sim
