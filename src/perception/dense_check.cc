#include "perception/dense_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/yaml_fields.h"
#include "perception/color.h"

namespace singulate::perception {

void DenseCheckConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.checkRange(match_radius, 0.001, 0.03, "match_radius", "m");
  s.checkRange(color_threshold, 0, 200, "color_threshold");
}

void VisibilityConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.checkRange(occlusion_margin_m, 0.001, 0.1, "occlusion_margin_m", "m");
  s.checkRange(min_judged_fraction, 0.01, 1, "min_judged_fraction");
}

// A dense grid over the after unit's bounding box with cells of side 2 * radius, the
// points sorted by cell (counting sort): any ball of the radius touches at most 2x2x2 cells.
struct DenseChecker::Impl {
  DenseCheckConfig config;
  std::vector<Eigen::Vector3f> before_points, after_points;
  std::vector<int> after_pixels;  // the after unit's pixel indices, ascending (visibleScore)
  std::vector<Eigen::Vector3f> before_lab, after_lab;
  Eigen::Vector3f origin;
  float cell = 0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<int> cell_start;  // (nx * ny * nz + 1) offsets into order
  std::vector<int> order;       // after point indices sorted by cell

  int cellIndex(int ix, int iy, int iz) const { return (iz * ny + iy) * nx + ix; }

  // Calls on_match(i) for every before point i that, moved by motion_B, has an after point
  // within `radius` (at most config.match_radius, which the grid is built for) of similar colour.
  template <typename OnMatch>
  void forEachMatch(const Eigen::Isometry3d& motion_B, double radius, OnMatch on_match) const {
    const Eigen::Matrix3f R = motion_B.linear().cast<float>();
    const Eigen::Vector3f t = motion_B.translation().cast<float>();
    const auto r2 = static_cast<float>(radius * radius);
    const auto c_thr = static_cast<float>(config.color_threshold);
    for (std::size_t i = 0; i < before_points.size(); ++i) {
      const Eigen::Vector3f p = R * before_points[i] + t;
      const Eigen::Vector3f& lab = before_lab[i];
      if (forNeighbours(p, [&](int j) {
            return (after_points[static_cast<std::size_t>(j)] - p).squaredNorm() <= r2 &&
                   deltaE(after_lab[static_cast<std::size_t>(j)], lab) <= c_thr;
          })) {
        on_match(i);
      }
    }
  }

  // Calls visit(j) for every after point j that may lie within the radius of p; stops when visit returns true.
  template <typename Visit>
  bool forNeighbours(const Eigen::Vector3f& p, Visit visit) const {
    const float r = static_cast<float>(config.match_radius);
    const int x0 = static_cast<int>(std::floor((p.x() - r - origin.x()) / cell));
    const int y0 = static_cast<int>(std::floor((p.y() - r - origin.y()) / cell));
    const int z0 = static_cast<int>(std::floor((p.z() - r - origin.z()) / cell));
    for (int iz = std::max(z0, 0); iz <= std::min(z0 + 1, nz - 1); ++iz) {
      for (int iy = std::max(y0, 0); iy <= std::min(y0 + 1, ny - 1); ++iy) {
        for (int ix = std::max(x0, 0); ix <= std::min(x0 + 1, nx - 1); ++ix) {
          const int c = cellIndex(ix, iy, iz);
          for (int k = cell_start[static_cast<std::size_t>(c)]; k < cell_start[static_cast<std::size_t>(c) + 1]; ++k) {
            if (visit(order[static_cast<std::size_t>(k)])) return true;
          }
        }
      }
    }
    return false;
  }
};

DenseChecker::DenseChecker(const SpatialUnit& before, const SpatialUnit& after, const DenseCheckConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Problems problems;
  config.validate(&problems, "<config>", "dense");
  problems.throwIfAny();
  Impl& m = *impl_;
  m.config = config;
  auto copy = [](const SpatialUnit& u, std::vector<Eigen::Vector3f>* pts, std::vector<Eigen::Vector3f>* lab) {
    pts->resize(static_cast<std::size_t>(u.size()));
    lab->resize(static_cast<std::size_t>(u.size()));
    for (int i = 0; i < u.size(); ++i) {
      (*pts)[static_cast<std::size_t>(i)] = u.points_B.row(i).transpose().cast<float>();
      (*lab)[static_cast<std::size_t>(i)] = rgbToLab(u.colors_rgb(i, 0), u.colors_rgb(i, 1), u.colors_rgb(i, 2));
    }
  };
  m.after_pixels = after.pixel_indices;
  std::sort(m.after_pixels.begin(), m.after_pixels.end());
  copy(before, &m.before_points, &m.before_lab);
  copy(after, &m.after_points, &m.after_lab);
  if (m.after_points.empty()) return;

  // Grid over the after points, cells grown if the box would need too many.
  Eigen::Vector3f lo = m.after_points.front(), hi = lo;
  for (const auto& p : m.after_points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  m.origin = lo;
  m.cell = static_cast<float>(2.0 * config.match_radius);
  auto dims = [&] {
    m.nx = static_cast<int>((hi.x() - lo.x()) / m.cell) + 1;
    m.ny = static_cast<int>((hi.y() - lo.y()) / m.cell) + 1;
    m.nz = static_cast<int>((hi.z() - lo.z()) / m.cell) + 1;
  };
  dims();
  while (static_cast<double>(m.nx) * m.ny * m.nz > 4e6) {
    m.cell *= 2;
    dims();
  }
  const auto num_cells = static_cast<std::size_t>(m.nx) * m.ny * m.nz;
  std::vector<int> cell_of(m.after_points.size());
  m.cell_start.assign(num_cells + 1, 0);
  for (std::size_t j = 0; j < m.after_points.size(); ++j) {
    const Eigen::Vector3f d = (m.after_points[j] - lo) / m.cell;
    const int c = m.cellIndex(std::min(static_cast<int>(d.x()), m.nx - 1), std::min(static_cast<int>(d.y()), m.ny - 1),
                              std::min(static_cast<int>(d.z()), m.nz - 1));
    cell_of[j] = c;
    ++m.cell_start[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < num_cells; ++c) m.cell_start[c + 1] += m.cell_start[c];
  m.order.resize(m.after_points.size());
  std::vector<int> fill(m.cell_start.begin(), m.cell_start.end() - 1);
  for (std::size_t j = 0; j < m.after_points.size(); ++j) {
    m.order[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[j])]++)] = static_cast<int>(j);
  }
}

DenseChecker::~DenseChecker() = default;

double DenseChecker::score(const Eigen::Isometry3d& motion_B) const {
  return score(motion_B, impl_->config.match_radius);
}

double DenseChecker::score(const Eigen::Isometry3d& motion_B, double radius) const {
  const Impl& m = *impl_;
  if (m.before_points.empty() || m.after_points.empty()) return 0.0;
  int matched = 0;
  m.forEachMatch(motion_B, std::min(radius, m.config.match_radius), [&](std::size_t) { ++matched; });
  return static_cast<double>(matched) / static_cast<double>(m.before_points.size());
}

double DenseChecker::visibleScore(const Eigen::Isometry3d& motion_B, double radius, const Frame& after_frame,
                                  const VisibilityConfig& visibility) const {
  const Impl& m = *impl_;
  if (!visibility.enabled) return score(motion_B, radius);
  if (m.before_points.empty() || m.after_points.empty()) return 0.0;
  std::vector<std::uint8_t> hit(m.before_points.size(), 0);
  m.forEachMatch(motion_B, std::min(radius, m.config.match_radius), [&](std::size_t i) { hit[i] = 1; });
  const CameraIntrinsics& k = after_frame.intrinsics;
  const Eigen::Isometry3d X_CB_motion = after_frame.X_BC.inverse() * motion_B;
  std::size_t matched = 0, judged = 0;
  for (std::size_t i = 0; i < m.before_points.size(); ++i) {
    if (hit[i]) {
      ++matched, ++judged;
      continue;
    }
    const Eigen::Vector3d p_C = X_CB_motion * m.before_points[i].cast<double>();
    if (p_C.z() <= 0) continue;
    const Eigen::Vector2d pixel = project(k, p_C);
    const int u = static_cast<int>(std::lround(pixel.x())), v = static_cast<int>(std::lround(pixel.y()));
    if (u < 0 || v < 0 || u >= k.width || v >= k.height) continue;
    const double z = after_frame.depthAt(u, v);
    if (z <= 0) continue;
    const bool hidden = z < p_C.z() - visibility.occlusion_margin_m;
    if (hidden && !std::binary_search(m.after_pixels.begin(), m.after_pixels.end(), v * k.width + u)) continue;
    ++judged;
  }
  const double floor = visibility.min_judged_fraction * static_cast<double>(m.before_points.size());
  return static_cast<double>(matched) / std::max(static_cast<double>(judged), floor);
}

std::vector<std::uint8_t> DenseChecker::matched(const Eigen::Isometry3d& motion_B) const {
  const Impl& m = *impl_;
  std::vector<std::uint8_t> out(m.before_points.size(), 0);
  if (m.after_points.empty()) return out;
  m.forEachMatch(motion_B, m.config.match_radius, [&](std::size_t i) { out[i] = 1; });
  return out;
}

}  // namespace singulate::perception
