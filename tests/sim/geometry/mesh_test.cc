#include "sim/geometry/mesh.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "common/paths.h"

namespace singulate::sim {
namespace {

TEST(Primitives, BoxHasTwelveOutwardTrianglesAndTheRightBounds) {
  const TriMesh m = makeBoxMesh({0.1, 0.2, 0.3});
  EXPECT_EQ(m.triangleCount(), 12u);
  const auto [lo, hi] = m.bounds();
  EXPECT_NEAR(hi.x() - lo.x(), 0.1, 1e-6);
  EXPECT_NEAR(hi.z() - lo.z(), 0.3, 1e-6);
  for (std::size_t i = 0; i < m.indices.size(); i += 3) {
    const Eigen::Vector3f a = m.positions[m.indices[i]], b = m.positions[m.indices[i + 1]], c = m.positions[m.indices[i + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    EXPECT_GT(n.dot((a + b + c) / 3), 0) << "triangle " << i / 3 << " faces inward";
  }
}

TEST(Primitives, CylinderAndSphereHaveTheirSize) {
  const auto [clo, chi] = makeCylinderMesh(0.05, 0.2, 24).bounds();
  EXPECT_NEAR(chi.z() - clo.z(), 0.2, 1e-6);
  EXPECT_NEAR(chi.x(), 0.05, 1e-6);
  const TriMesh s = makeSphereMesh(0.1, 8);
  for (const auto& p : s.positions) EXPECT_NEAR(p.norm(), 0.1, 1e-6);
}

TEST(LoadMeshFile, ReadsAShippedItemWithItsTexture) {
  const auto parts = loadMeshFile(dataPath("assets/objects/box_checker/mesh.obj"));
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].triangleCount(), 12u);
  EXPECT_FALSE(parts[0].texture.empty());
  EXPECT_EQ(parts[0].uvs.size(), parts[0].positions.size());
}

TEST(LoadMeshFile, ReadsEveryPartOfACompoundItem) {
  EXPECT_EQ(loadMeshFile(dataPath("assets/objects/toy_ring/mesh.obj")).size(), 8u);
}

TEST(LoadMeshFile, MissingOrMalformedFilesAreInputErrors) {
  EXPECT_THROW(loadMeshFile("/nonexistent/mesh.obj"), InputError);
  const auto path = std::filesystem::temp_directory_path() / "singulate_bad_mesh.obj";
  { std::ofstream(path) << "this is not\na mesh { at all\nf 9 9 9\n"; }
  try {
    loadMeshFile(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace singulate::sim
