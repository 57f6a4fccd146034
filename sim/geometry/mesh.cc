#include "sim/geometry/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "common/file_io.h"

namespace singulate::sim {
namespace {

// Appends one flat-shaded quad (a, b, c, d counter-clockwise seen from outside).
void addQuad(TriMesh* m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
             const Eigen::Vector3f& d) {
  const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
  const auto base = static_cast<std::uint32_t>(m->positions.size());
  for (const Eigen::Vector3f* p : {&a, &b, &c, &d}) {
    m->positions.push_back(*p);
    m->normals.push_back(n);
  }
  m->uvs.push_back({0, 0});
  m->uvs.push_back({1, 0});
  m->uvs.push_back({1, 1});
  m->uvs.push_back({0, 1});
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m->indices.push_back(base + i);
}

// Meshes (with their textures) of table-top items and robot links are far below these:
// the bounds keep a hostile file from costing minutes of hull building or gigabytes.
constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{64} << 20;
constexpr std::size_t kMaxMeshTriangles = 200000;
}  // namespace

std::pair<Eigen::Vector3f, Eigen::Vector3f> TriMesh::bounds() const {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = -lo;
  for (const auto& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}


std::vector<TriMesh> loadMeshFile(const std::filesystem::path& path, double scale) {
  requireInputFile(path, "mesh file", kMaxMeshFileBytes);
  Assimp::Importer importer;
  // No vertex joining: it would reorder vertices in a way we do not control.
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                                                              aiProcess_SortByPType);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || scene->mNumMeshes == 0) {
    throw InputError(path.string(), "", fmt::format("cannot read mesh: {}", importer.GetErrorString()));
  }
  std::vector<TriMesh> parts;
  std::size_t total_faces = 0;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* src = scene->mMeshes[mi];
    if (!(src->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;  // stray points or lines
    total_faces += src->mNumFaces;
    if (total_faces > kMaxMeshTriangles) {
      throw InputError(path.string(), "", fmt::format("mesh has more than {} triangles", kMaxMeshTriangles));
    }
    TriMesh m;
    const float s = static_cast<float>(scale);
    for (unsigned v = 0; v < src->mNumVertices; ++v) {
      const aiVector3D& p = src->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw InputError(path.string(), fmt::format("mesh {} vertex {}", mi, v), "non-finite vertex position");
      }
      m.positions.emplace_back(p.x * s, p.y * s, p.z * s);
      const aiVector3D n = src->HasNormals() ? src->mNormals[v] : aiVector3D(0, 0, 1);
      m.normals.emplace_back(Eigen::Vector3f(n.x, n.y, n.z).normalized());
      if (src->HasTextureCoords(0)) m.uvs.emplace_back(src->mTextureCoords[0][v].x, src->mTextureCoords[0][v].y);
      if (src->HasVertexColors(0)) {
        const aiColor4D& c = src->mColors[0][v];
        m.colours.emplace_back(c.r, c.g, c.b);
      }
    }
    for (unsigned f = 0; f < src->mNumFaces; ++f) {
      const aiFace& face = src->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k) m.indices.push_back(face.mIndices[k]);
    }
    // Material: diffuse colour and an optional diffuse texture file beside the mesh.
    if (src->mMaterialIndex < scene->mNumMaterials) {
      const aiMaterial* mat = scene->mMaterials[src->mMaterialIndex];
      aiColor3D kd(0.7f, 0.7f, 0.7f);
      if (mat->Get(AI_MATKEY_COLOR_DIFFUSE, kd) == AI_SUCCESS) m.colour = {kd.r, kd.g, kd.b};
      aiString tex;
      if (mat->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS) {
        const std::filesystem::path tex_path = path.parent_path() / tex.C_Str();
        requireInputFile(tex_path, "texture image of mesh " + path.string(), kMaxMeshFileBytes);
        try {
          m.texture = cv::imread(tex_path.string(), cv::IMREAD_COLOR);
        } catch (const cv::Exception& e) {
          throw InputError(tex_path.string(), "", "cannot decode texture image: " + e.err);
        }
        if (m.texture.empty()) throw InputError(tex_path.string(), "", "cannot read texture image of mesh " + path.string());
        if (m.uvs.size() != m.positions.size()) throw InputError(path.string(), "", "textured mesh has no texture coordinates");
      }
    }
    if (m.indices.empty()) continue;
    parts.push_back(std::move(m));
  }
  if (parts.empty()) throw InputError(path.string(), "", "mesh has no triangles");
  return parts;
}

TriMesh makeBoxMesh(const Eigen::Vector3d& size) {
  const Eigen::Vector3f h = (0.5 * size).cast<float>();
  auto P = [&](float x, float y, float z) { return Eigen::Vector3f(x * h.x(), y * h.y(), z * h.z()); };
  TriMesh m;
  addQuad(&m, P(1, -1, -1), P(1, 1, -1), P(1, 1, 1), P(1, -1, 1));      // +x
  addQuad(&m, P(-1, 1, -1), P(-1, -1, -1), P(-1, -1, 1), P(-1, 1, 1));  // -x
  addQuad(&m, P(1, 1, -1), P(-1, 1, -1), P(-1, 1, 1), P(1, 1, 1));      // +y
  addQuad(&m, P(-1, -1, -1), P(1, -1, -1), P(1, -1, 1), P(-1, -1, 1));  // -y
  addQuad(&m, P(-1, -1, 1), P(1, -1, 1), P(1, 1, 1), P(-1, 1, 1));      // +z
  addQuad(&m, P(-1, 1, -1), P(1, 1, -1), P(1, -1, -1), P(-1, -1, -1));  // -z
  return m;
}

TriMesh makeCylinderMesh(double radius, double length, int segments) {
  TriMesh m;
  const float r = static_cast<float>(radius), hz = static_cast<float>(0.5 * length);
  const float step = 2.0f * std::numbers::pi_v<float> / static_cast<float>(segments);
  // Side: smooth normals, one vertex pair per segment edge.
  for (int i = 0; i <= segments; ++i) {
    const float a = step * static_cast<float>(i);
    const Eigen::Vector3f n(std::cos(a), std::sin(a), 0);
    m.positions.push_back({r * n.x(), r * n.y(), -hz});
    m.positions.push_back({r * n.x(), r * n.y(), hz});
    m.normals.push_back(n);
    m.normals.push_back(n);
    const float u = static_cast<float>(i) / static_cast<float>(segments);
    m.uvs.push_back({u, 0});
    m.uvs.push_back({u, 1});
  }
  for (int i = 0; i < segments; ++i) {
    const auto b = static_cast<std::uint32_t>(2 * i);
    for (std::uint32_t k : {b, b + 2, b + 3, b, b + 3, b + 1}) m.indices.push_back(k);
  }
  // Caps: a centre vertex and a fan.
  for (int cap = 0; cap < 2; ++cap) {
    const float z = cap == 0 ? -hz : hz;
    const Eigen::Vector3f n(0, 0, cap == 0 ? -1.0f : 1.0f);
    const auto centre = static_cast<std::uint32_t>(m.positions.size());
    m.positions.push_back({0, 0, z});
    m.normals.push_back(n);
    m.uvs.push_back({0.5f, 0.5f});
    for (int i = 0; i <= segments; ++i) {
      const float a = step * static_cast<float>(i);
      m.positions.push_back({r * std::cos(a), r * std::sin(a), z});
      m.normals.push_back(n);
      m.uvs.push_back({0.5f + 0.5f * std::cos(a), 0.5f + 0.5f * std::sin(a)});
    }
    for (int i = 0; i < segments; ++i) {
      const auto a = centre + 1 + static_cast<std::uint32_t>(i);
      if (cap == 0) {
        for (std::uint32_t k : {centre, a + 1, a}) m.indices.push_back(k);
      } else {
        for (std::uint32_t k : {centre, a, a + 1}) m.indices.push_back(k);
      }
    }
  }
  return m;
}

TriMesh makeSphereMesh(double radius, int segments) {
  TriMesh m;
  const int rings = segments, sectors = 2 * segments;
  const float r = static_cast<float>(radius);
  for (int i = 0; i <= rings; ++i) {
    const float theta = std::numbers::pi_v<float> * static_cast<float>(i) / static_cast<float>(rings);
    for (int j = 0; j <= sectors; ++j) {
      const float phi = 2.0f * std::numbers::pi_v<float> * static_cast<float>(j) / static_cast<float>(sectors);
      const Eigen::Vector3f n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      m.positions.push_back(r * n);
      m.normals.push_back(n);
      m.uvs.push_back({static_cast<float>(j) / static_cast<float>(sectors), static_cast<float>(i) / static_cast<float>(rings)});
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sectors; ++j) {
      const auto a = static_cast<std::uint32_t>(i * (sectors + 1) + j);
      const auto b = a + static_cast<std::uint32_t>(sectors + 1);
      for (std::uint32_t k : {a, b, b + 1, a, b + 1, a + 1}) m.indices.push_back(k);
    }
  }
  return m;
}

}  // namespace singulate::sim
