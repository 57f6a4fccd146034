// Generates the shipped object library, assets/objects/<type>/{mesh.obj, mesh.mtl,
// texture.png, item.yaml}. Run by hand after changing it; its output is committed.
//
//   build/tools/make_objects --out assets/objects
//
// Textures are seeded, high-contrast patterns (checkers, blocks, stripes, dots)
// so that Harris corners and optical flow have something to hold on to; the
// green items have none, for the shape-based registration of paper Sec. VI-D.
// Sizes are metres and lie within 2-10 cm; masses are plausible for the sizes.

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/random.h"
#include "tools/singulate/commands.h"
#include "sim/geometry/mesh.h"

namespace fs = std::filesystem;
using singulate::RandomGenerator;
using singulate::sim::TriMesh;

namespace {

// ---- textures ---------------------------------------------------------------
cv::Scalar randomColour(RandomGenerator& rng) {
  // Saturated colours: strong gradients for the corner detector.
  static const cv::Scalar palette[] = {{40, 40, 220}, {220, 60, 40}, {40, 200, 230}, {30, 30, 30},
                                       {240, 240, 240}, {200, 40, 200}, {40, 160, 40}, {0, 120, 255}};
  return palette[rng.uniformInt(0, 7)];
}

cv::Mat checkerTexture(RandomGenerator& rng, int cells) {
  cv::Mat t(256, 256, CV_8UC3);
  const cv::Scalar a = randomColour(rng), b = cv::Scalar(245, 245, 245);
  const int s = 256 / cells;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) cv::rectangle(t, {j * s, i * s, s, s}, (i + j) % 2 ? a : b, cv::FILLED);
  return t;
}

cv::Mat blocksTexture(RandomGenerator& rng, int count) {
  cv::Mat t(256, 256, CV_8UC3, cv::Scalar(235, 235, 235));
  for (int k = 0; k < count; ++k) {
    const int x = static_cast<int>(rng.uniformInt(0, 220)), y = static_cast<int>(rng.uniformInt(0, 220));
    const int w = static_cast<int>(rng.uniformInt(16, 70)), h = static_cast<int>(rng.uniformInt(16, 70));
    cv::rectangle(t, {x, y, w, h}, randomColour(rng), cv::FILLED);
  }
  return t;
}

cv::Mat stripesTexture(RandomGenerator& rng) {
  cv::Mat t(256, 256, CV_8UC3, cv::Scalar(240, 240, 240));
  const cv::Scalar c = randomColour(rng);
  for (int x = 0; x < 256; x += 32) cv::rectangle(t, {x, 0, 14, 256}, c, cv::FILLED);
  for (int k = 0; k < 6; ++k) {  // cross marks break the stripes into corners
    const int y = static_cast<int>(rng.uniformInt(10, 230));
    cv::rectangle(t, {0, y, 256, 10}, randomColour(rng), cv::FILLED);
  }
  return t;
}

cv::Mat dotsTexture(RandomGenerator& rng) {
  cv::Mat t(256, 256, CV_8UC3, cv::Scalar(245, 245, 245));
  for (int k = 0; k < 14; ++k) {
    const cv::Point c(static_cast<int>(rng.uniformInt(20, 236)), static_cast<int>(rng.uniformInt(20, 236)));
    cv::circle(t, c, static_cast<int>(rng.uniformInt(8, 20)), randomColour(rng), cv::FILLED);
    cv::rectangle(t, {c.x - 4, c.y - 4, 8, 8}, cv::Scalar(20, 20, 20), cv::FILLED);
  }
  return t;
}

cv::Mat labelTexture(RandomGenerator& rng) {  // toiletry-style: a band with blocks of "print"
  cv::Mat t(256, 256, CV_8UC3, randomColour(rng));
  cv::rectangle(t, {0, 80, 256, 96}, cv::Scalar(250, 250, 250), cv::FILLED);
  for (int k = 0; k < 10; ++k) {
    cv::rectangle(t, {static_cast<int>(rng.uniformInt(0, 230)), static_cast<int>(rng.uniformInt(88, 160)),
                      static_cast<int>(rng.uniformInt(8, 30)), 10},
                  randomColour(rng), cv::FILLED);
  }
  return t;
}

// ---- geometry ---------------------------------------------------------------
TriMesh translated(TriMesh m, const Eigen::Vector3f& offset) {
  for (auto& p : m.positions) p += offset;
  return m;
}

// A straight prism over a convex polygon (counter-clockwise, xy), from z0 to z1.
TriMesh prismMesh(const std::vector<Eigen::Vector2f>& poly, float z0, float z1) {
  TriMesh m;
  const auto n = static_cast<std::uint32_t>(poly.size());
  auto add = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& normal, const Eigen::Vector2f& uv) {
    m.positions.push_back(p);
    m.normals.push_back(normal);
    m.uvs.push_back(uv);
    return static_cast<std::uint32_t>(m.positions.size() - 1);
  };
  for (int cap = 0; cap < 2; ++cap) {
    const float z = cap ? z1 : z0;
    const Eigen::Vector3f normal(0, 0, cap ? 1.f : -1.f);
    std::vector<std::uint32_t> ids;
    for (const auto& q : poly) ids.push_back(add({q.x(), q.y(), z}, normal, {q.x() * 10 + 0.5f, q.y() * 10 + 0.5f}));
    for (std::uint32_t i = 1; i + 1 < n; ++i) {
      if (cap) {
        m.indices.insert(m.indices.end(), {ids[0], ids[i], ids[i + 1]});
      } else {
        m.indices.insert(m.indices.end(), {ids[0], ids[i + 1], ids[i]});
      }
    }
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const Eigen::Vector2f a = poly[i], b = poly[(i + 1) % n];
    const Eigen::Vector2f e = (b - a).normalized();
    const Eigen::Vector3f normal(e.y(), -e.x(), 0);
    const auto i0 = add({a.x(), a.y(), z0}, normal, {0, 0});
    const auto i1 = add({b.x(), b.y(), z0}, normal, {1, 0});
    const auto i2 = add({b.x(), b.y(), z1}, normal, {1, 1});
    const auto i3 = add({a.x(), a.y(), z1}, normal, {0, 1});
    m.indices.insert(m.indices.end(), {i0, i1, i2, i0, i2, i3});
  }
  return m;
}

TriMesh box(float x, float y, float z, const Eigen::Vector3f& at = Eigen::Vector3f::Zero()) {
  return translated(singulate::sim::makeBoxMesh(Eigen::Vector3d(x, y, z)), at);
}

// ---- writing ----------------------------------------------------------------
struct ItemDef {
  std::string name;
  std::vector<TriMesh> parts;
  cv::Mat texture;                 // empty: plain colour
  Eigen::Vector3f colour{0.8f, 0.8f, 0.8f};
  double density = 500.0;          // kg/m^3, for the mass from the bounding volume
  double friction = 0.6;
  double restitution = 0.1;
  std::vector<std::string> tags;
};

void writeItem(const ItemDef& item, const fs::path& root) {
  const fs::path dir = root / item.name;
  fs::create_directories(dir);
  std::ofstream obj(dir / "mesh.obj");
  obj << "# Generated by tools/make_objects.cc: " << item.name << " (metres)\nmtllib mesh.mtl\n";
  std::size_t base = 1;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (std::size_t k = 0; k < item.parts.size(); ++k) {
    const TriMesh& m = item.parts[k];
    obj << "o part" << k << "\nusemtl surface\n";
    for (const auto& p : m.positions) {
      obj << fmt::format("v {:.6f} {:.6f} {:.6f}\n", p.x(), p.y(), p.z());
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    for (const auto& t : m.uvs) obj << fmt::format("vt {:.5f} {:.5f}\n", t.x(), t.y());
    for (const auto& n : m.normals) obj << fmt::format("vn {:.5f} {:.5f} {:.5f}\n", n.x(), n.y(), n.z());
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
      obj << "f";
      for (int c = 0; c < 3; ++c) {
        const std::size_t v = m.indices[i + static_cast<std::size_t>(c)] + base;
        obj << fmt::format(" {0}/{0}/{0}", v);
      }
      obj << "\n";
    }
    base += m.positions.size();
  }
  std::ofstream mtl(dir / "mesh.mtl");
  mtl << "newmtl surface\n"
      << fmt::format("Kd {:.3f} {:.3f} {:.3f}\n", item.colour.x(), item.colour.y(), item.colour.z()) << "Ka 0 0 0\nKs 0 0 0\n";
  if (!item.texture.empty()) {
    mtl << "map_Kd texture.png\n";
    cv::imwrite((dir / "texture.png").string(), item.texture);
  }
  const Eigen::Vector3f size = hi - lo;
  // Mass from a filled fraction of the bounding box: items are light, hollow-ish objects.
  double volume = 0.0;
  for (const TriMesh& m : item.parts) {
    const auto [plo, phi] = m.bounds();
    volume += double((phi - plo).prod());
  }
  // At least 20 g: lighter bodies squeezed by a 20 N gripper make the contact solver unstable.
  const double mass = std::max(0.02, item.density * volume);
  std::ofstream yaml(dir / "item.yaml");
  yaml << "# Generated by tools/make_objects.cc. Size " << fmt::format("{:.3f} x {:.3f} x {:.3f}", size.x(), size.y(), size.z())
       << " m.\n";
  yaml << "mesh: mesh.obj\n";
  yaml << "collision: " << (item.parts.size() > 1 ? "convex_parts" : "convex_hull") << "\n";
  yaml << fmt::format("mass: {:.4f}      # kg\nfriction: {}\nrestitution: {}\nrolling_friction: 0.002\n", mass,
                      item.friction, item.restitution);
  yaml << "tags: [";
  for (std::size_t i = 0; i < item.tags.size(); ++i) yaml << (i ? ", " : "") << item.tags[i];
  yaml << "]\n";
}

std::vector<TriMesh> ringParts(float r_out, float r_in, float height, int segments) {
  std::vector<TriMesh> parts;
  const float step = 2 * std::numbers::pi_v<float> / static_cast<float>(segments);
  for (int i = 0; i < segments; ++i) {
    const float a0 = step * static_cast<float>(i), a1 = a0 + step;
    auto at = [](float r, float a) { return Eigen::Vector2f(r * std::cos(a), r * std::sin(a)); };
    parts.push_back(prismMesh({at(r_in, a0), at(r_out, a0), at(r_out, a1), at(r_in, a1)}, -height / 2, height / 2));
  }
  return parts;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Generate the Singulate object library"};
  std::string out = "assets/objects";
  std::uint64_t seed = 2026;
  app.add_option("--out", out, "output folder");
  app.add_option("--seed", seed, "texture seed")->check(singulate::cli::seedCheck());
  CLI11_PARSE(app, argc, argv);
  RandomGenerator rng(seed);
  const Eigen::Vector3f white(1, 1, 1), green(0.15f, 0.62f, 0.2f);
  using singulate::sim::makeCylinderMesh;
  std::vector<ItemDef> items = {
      {"box_checker", {box(0.06f, 0.04f, 0.03f)}, checkerTexture(rng, 6), white, 450, 0.8, 0.1, {"textured", "box"}},
      {"box_stripes", {box(0.08f, 0.05f, 0.03f)}, stripesTexture(rng), white, 400, 0.8, 0.1, {"textured", "box"}},
      {"box_blocks", {box(0.10f, 0.06f, 0.04f)}, blocksTexture(rng, 14), white, 300, 0.8, 0.1, {"textured", "box"}},
      {"box_flat", {box(0.09f, 0.065f, 0.02f)}, blocksTexture(rng, 20), white, 600, 0.8, 0.1, {"textured", "box"}},
      {"cube_dots", {box(0.045f, 0.045f, 0.045f)}, dotsTexture(rng), white, 400, 0.8, 0.1, {"textured", "box"}},
      {"can_checker", {makeCylinderMesh(0.025, 0.07, 20)}, checkerTexture(rng, 8), white, 500, 0.8, 0.1,
       {"textured", "cylinder"}},
      {"can_bands", {makeCylinderMesh(0.02, 0.05, 20)}, stripesTexture(rng), white, 500, 0.8, 0.1, {"textured", "cylinder"}},
      {"toy_l", {box(0.07f, 0.025f, 0.025f, {0.0f, -0.0125f, 0}), box(0.025f, 0.035f, 0.025f, {-0.0225f, 0.0175f, 0})},
       blocksTexture(rng, 12), white, 500, 0.8, 0.2, {"textured", "toy"}},
      {"toy_cross", {box(0.07f, 0.022f, 0.022f), box(0.022f, 0.024f, 0.022f, {0, 0.023f, 0}),
                     box(0.022f, 0.024f, 0.022f, {0, -0.023f, 0})},
       checkerTexture(rng, 4), white, 500, 0.8, 0.2, {"textured", "toy"}},
      {"toy_ring", ringParts(0.035f, 0.02f, 0.02f, 8), dotsTexture(rng), white, 500, 0.8, 0.2, {"textured", "toy"}},
      {"toy_t", {box(0.07f, 0.022f, 0.025f, {0, 0.024f, 0}), box(0.022f, 0.05f, 0.025f, {0, -0.012f, 0})},
       stripesTexture(rng), white, 500, 0.8, 0.2, {"textured", "toy"}},
      {"toiletry_bottle", {makeCylinderMesh(0.012, 0.035, 16), translated(makeCylinderMesh(0.007, 0.01, 12), {0, 0, 0.0225f})},
       labelTexture(rng), white, 700, 0.7, 0.1, {"textured", "toiletry"}},
      {"toiletry_tube", {box(0.04f, 0.016f, 0.012f)}, labelTexture(rng), white, 800, 0.7, 0.1, {"textured", "toiletry"}},
      {"toiletry_floss", {box(0.025f, 0.025f, 0.011f)}, dotsTexture(rng), white, 600, 0.7, 0.1, {"textured", "toiletry"}},
      {"toiletry_jar", {makeCylinderMesh(0.016, 0.022, 16)}, labelTexture(rng), white, 700, 0.7, 0.1,
       {"textured", "toiletry"}},
      {"toiletry_soap", {box(0.04f, 0.028f, 0.015f)}, checkerTexture(rng, 5), white, 900, 0.6, 0.1,
       {"textured", "toiletry"}},
      {"green_box", {box(0.06f, 0.045f, 0.03f)}, {}, green, 450, 0.8, 0.1, {"untextured", "green", "box"}},
      {"green_cylinder", {makeCylinderMesh(0.02, 0.06, 20)}, {}, green, 500, 0.8, 0.1, {"untextured", "green", "cylinder"}},
      {"green_l", {box(0.07f, 0.025f, 0.025f, {0.0f, -0.0125f, 0}), box(0.025f, 0.035f, 0.025f, {-0.0225f, 0.0175f, 0})},
       {}, green, 500, 0.8, 0.2, {"untextured", "green", "toy"}},
  };
  // The bottle's cap joins its body into one convex hull: keep it one part.
  for (auto& item : items) {
    if (item.name == "toiletry_bottle") {
      TriMesh merged = item.parts[0];
      const auto offset = static_cast<std::uint32_t>(merged.positions.size());
      const TriMesh& cap = item.parts[1];
      merged.positions.insert(merged.positions.end(), cap.positions.begin(), cap.positions.end());
      merged.normals.insert(merged.normals.end(), cap.normals.begin(), cap.normals.end());
      merged.uvs.insert(merged.uvs.end(), cap.uvs.begin(), cap.uvs.end());
      for (auto i : cap.indices) merged.indices.push_back(i + offset);
      for (auto& p : merged.positions) p.z() -= 0.005f;  // centre the bounding box
      item.parts = {merged};
    }
  }
  for (const auto& item : items) writeItem(item, out);
  fmt::print("wrote {} item types to {}\n", items.size(), out);
  return 0;
}
