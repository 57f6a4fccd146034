#include "tests/perception/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace singulate::testing {
namespace {

std::uint32_t hash(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  std::uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u ^ (c + 0x165667B1u) * 0xC2B2AE3Du ^ d * 0x27D4EB2Fu;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}

// Ray (origin o, direction d, both box frame) against the box [-h, h]; returns entry t or +inf.
double slab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h, int* axis, int* sign) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (std::abs(o[i]) > h[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (-h[i] - o[i]) / d[i], b = (h[i] - o[i]) / d[i];
    int s = -1;
    if (a > b) {
      std::swap(a, b);
      s = 1;
    }
    if (a > t0) {
      t0 = a;
      *axis = i;
      *sign = s;
    }
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t0 <= 0) return std::numeric_limits<double>::infinity();
  return t0;
}

cv::Vec3b boxColor(const SyntheticBox& box, const Eigen::Vector3d& p_O, int axis, int sign) {
  // Top face lit fully, sides a little darker (in the box frame, so colours move with it).
  const double shade = axis == 2 ? 1.0 : (axis == 0 ? 0.85 : 0.75);
  cv::Vec3b c = box.color_bgr;
  if (box.checker_cell_m > 0) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const auto ia = static_cast<std::int64_t>(std::floor(p_O[a] / box.checker_cell_m));
    const auto ib = static_cast<std::int64_t>(std::floor(p_O[b] / box.checker_cell_m));
    if ((ia + ib) % 2 != 0) c = box.checker_bgr;
  } else if (box.textured) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const double cell = 0.008;
    const auto ia = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(p_O[a] / cell)) + 1000);
    const auto ib = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(p_O[b] / cell)) + 1000);
    const std::uint32_t h = hash(box.texture_seed, ia, ib, static_cast<std::uint32_t>(axis * 2 + (sign > 0)));
    c = cv::Vec3b(static_cast<std::uint8_t>(h & 0xFF), static_cast<std::uint8_t>((h >> 8) & 0xFF),
                  static_cast<std::uint8_t>((h >> 16) & 0xFF));
  }
  return cv::Vec3b(static_cast<std::uint8_t>(c[0] * shade), static_cast<std::uint8_t>(c[1] * shade),
                   static_cast<std::uint8_t>(c[2] * shade));
}

}  // namespace

CameraIntrinsics testIntrinsics() { return CameraIntrinsics{}; }

Eigen::Isometry3d testCameraPose() {
  const Eigen::Vector3d eye(0.1, 0.0, 1.45), target(0.75, 0.0, 0.75);
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear().col(0) = x;
  X_BC.linear().col(1) = y;
  X_BC.linear().col(2) = z;
  X_BC.translation() = eye;
  return X_BC;
}

Frame renderScene(const SyntheticScene& scene, const CameraIntrinsics& k, const Eigen::Isometry3d& X_BC) {
  Frame f;
  f.intrinsics = k;
  f.X_BC = X_BC;
  f.rgb = cv::Mat(k.height, k.width, CV_8UC3, cv::Scalar(0, 0, 0));
  f.depth = cv::Mat::zeros(k.height, k.width, CV_16UC1);
  f.labels = cv::Mat::zeros(k.height, k.width, CV_16UC1);
  const Eigen::Vector3d eye = X_BC.translation();
  std::vector<Eigen::Isometry3d> X_OB;
  for (const SyntheticBox& b : scene.boxes) X_OB.push_back(b.X_BO.inverse());

  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d d_C((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);  // z = 1: t is the optical depth
      const Eigen::Vector3d d_B = X_BC.linear() * d_C;
      double best_t = std::numeric_limits<double>::infinity();
      cv::Vec3b color(0, 0, 0);
      int label = 0;
      // Table top.
      if (scene.has_table && std::abs(d_B.z()) > 1e-12) {
        const double t = (scene.table_z - eye.z()) / d_B.z();
        const Eigen::Vector3d p = eye + t * d_B;
        if (t > 0 && p.x() >= scene.table_min.x() && p.x() <= scene.table_max.x() && p.y() >= scene.table_min.y() &&
            p.y() <= scene.table_max.y()) {
          best_t = t;
          color = scene.table_bgr;
        }
      }
      // Boxes.
      for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
        const Eigen::Vector3d o = X_OB[i] * eye;
        const Eigen::Vector3d d = X_OB[i].linear() * d_B;
        int axis = 2, sign = 1;
        const double t = slab(o, d, scene.boxes[i].size / 2, &axis, &sign);
        if (t < best_t) {
          best_t = t;
          color = boxColor(scene.boxes[i], o + t * d, axis, sign);
          label = static_cast<int>(i) + 1;
        }
      }
      if (!std::isfinite(best_t)) continue;
      f.depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(best_t * 1000.0));
      f.rgb.at<cv::Vec3b>(v, u) = color;
      f.labels.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(label);
    }
  }
  return f;
}

SyntheticBox boxOnTable(double x, double y, double yaw, const Eigen::Vector3d& size, std::uint32_t seed,
                        double table_z) {
  SyntheticBox b;
  b.size = size;
  b.X_BO = Eigen::Translation3d(x, y, table_z + size.z() / 2) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  b.texture_seed = seed;
  const std::uint32_t h = hash(seed, 7, 11, 13);
  b.color_bgr = cv::Vec3b(static_cast<std::uint8_t>(60 + (h & 0x7F)), static_cast<std::uint8_t>(60 + ((h >> 8) & 0x7F)),
                          static_cast<std::uint8_t>(60 + ((h >> 16) & 0x7F)));
  return b;
}

SyntheticBox movedBox(const SyntheticBox& box, double dx, double dy, double dyaw) {
  SyntheticBox b = box;
  const Eigen::Vector3d c = box.X_BO.translation();
  b.X_BO = Eigen::Translation3d(c.x() + dx, c.y() + dy, c.z()) * Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()) *
           Eigen::Isometry3d(box.X_BO.linear());
  return b;
}

SyntheticScene pileScene(int n, double gap_m, std::uint32_t seed) {
  SyntheticScene s;
  const int cols = 4;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t h = hash(seed, static_cast<std::uint32_t>(i), 3, 5);
    const Eigen::Vector3d size(0.05 + 0.02 * ((h & 0xFF) / 255.0), 0.04 + 0.02 * (((h >> 8) & 0xFF) / 255.0),
                               0.03 + 0.04 * (((h >> 16) & 0xFF) / 255.0));
    const double pitch_x = 0.07 + gap_m, pitch_y = 0.07 + gap_m;
    const double x = 0.62 + (i / cols) * pitch_x, y = (i % cols - (cols - 1) / 2.0) * pitch_y;
    s.boxes.push_back(boxOnTable(x, y, 0.0, size, seed * 100 + static_cast<std::uint32_t>(i)));
  }
  return s;
}

int unitIdNear(const perception::SceneState& scene, double x, double y) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (const perception::SpatialUnit& u : scene.units) {
    const double d = (u.centroid_B.head<2>() - Eigen::Vector2d(x, y)).norm();
    if (d < best_d) {
      best_d = d;
      best = u.id;
    }
  }
  return best;
}

perception::SceneState segmentOrDie(const Frame& frame) {
  RandomGenerator rng(12345);
  perception::SegmentationResult r = perception::segmentScene(frame, perception::SegmentationConfig{}, rng);
  if (r.status != perception::SegmentationStatus::kOk) throw std::runtime_error("segmentation failed: " + r.reason);
  return std::move(r.scene);
}

perception::SpatialUnit onlyUnit(const SyntheticBox& box) {
  SyntheticScene scene;
  scene.boxes = {box};
  RandomGenerator rng(1);
  perception::SegmentationResult r = perception::segmentScene(renderScene(scene), perception::SegmentationConfig{}, rng);
  if (r.scene.units.size() != 1) {
    throw std::runtime_error("expected one unit, got " + std::to_string(r.scene.units.size()));
  }
  return std::move(r.scene.units.front());
}

}  // namespace singulate::testing
