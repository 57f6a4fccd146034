#include "perception/rigid_ransac.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>

#include "common/yaml_fields.h"

namespace singulate::perception {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

void RigidRansacConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.checkRange(max_candidates, 1, 20, "max_candidates");
  s.checkRange(iterations, 1, 10000, "iterations");
  s.checkRange(inlier_threshold, 0.0001, 0.05, "inlier_threshold", "m");
  s.checkRange(min_inliers, 3, 1000, "min_inliers");
  s.checkRange(min_sample_spread, 0, 0.05, "min_sample_spread", "m");
}

Eigen::Isometry3d fitRigid(const Points& from, const Points& to) {
  const Eigen::Matrix4d T = Eigen::umeyama(from.transpose(), to.transpose(), /*with_scaling=*/false);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.matrix() = T;
  return X;
}

Eigen::Isometry3d fitPlanar(const Points& from, const Points& to) {
  const Eigen::Matrix3d T2 = Eigen::umeyama(from.leftCols<2>().transpose(), to.leftCols<2>().transpose(),
                                            /*with_scaling=*/false);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().topLeftCorner<2, 2>() = T2.topLeftCorner<2, 2>();
  X.translation() << T2(0, 2), T2(1, 2), (to.col(2) - from.col(2)).mean();
  return X;
}

double rotationAngleDeg(const Eigen::Isometry3d& motion) {
  return Eigen::AngleAxisd(motion.linear()).angle() * 180.0 / M_PI;
}

std::string toString(CandidateSource source) { return source == CandidateSource::kSparse ? "sparse" : "shape"; }

namespace {

Points rows(const Points& m, const std::vector<int>& idx) {
  Points out(static_cast<Eigen::Index>(idx.size()), 3);
  for (std::size_t i = 0; i < idx.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(idx[i]);
  return out;
}

std::vector<int> inliersOf(const Eigen::Isometry3d& X, const Points& a, const Points& b, const std::vector<int>& pool,
                           double thr2) {
  std::vector<int> in;
  for (int i : pool) {
    if ((X * Eigen::Vector3d(a.row(i).transpose()) - b.row(i).transpose()).squaredNorm() < thr2) in.push_back(i);
  }
  return in;
}

// Smallest side of the triangle: degenerate (near-coincident or tiny) samples give wild fits.
double spread(const Points& m, int i, int j, int k) {
  const Eigen::Vector3d a = m.row(i), b = m.row(j), c = m.row(k);
  return std::min({(a - b).norm(), (b - c).norm(), (a - c).norm(), (b - a).cross(c - a).norm() / (c - b).norm()});
}

}  // namespace

std::vector<RigidCandidate> cascadedRansac(const Points& p_before_B, const Points& p_after_B,
                                           const RigidRansacConfig& config, RandomGenerator& rng) {
  Problems problems;
  config.validate(&problems, "<config>", "ransac");
  problems.throwIfAny();
  if (p_before_B.rows() != p_after_B.rows()) {
    throw InputError("<memory>", "p_after_B",
                     fmt::format("has {} rows but p_before_B has {}", p_after_B.rows(), p_before_B.rows()));
  }
  const double thr2 = config.inlier_threshold * config.inlier_threshold;
  std::vector<int> pool(static_cast<std::size_t>(p_before_B.rows()));
  for (std::size_t i = 0; i < pool.size(); ++i) pool[i] = static_cast<int>(i);

  std::vector<RigidCandidate> candidates;
  while (static_cast<int>(candidates.size()) < config.max_candidates &&
         static_cast<int>(pool.size()) >= config.min_inliers) {
    // Hypotheses from minimal samples of three pairs.
    const auto n = static_cast<std::int64_t>(pool.size());
    std::vector<int> best_inliers;
    for (int it = 0; it < config.iterations; ++it) {
      const int i = pool[static_cast<std::size_t>(rng.uniformInt(0, n - 1))];
      const int j = pool[static_cast<std::size_t>(rng.uniformInt(0, n - 1))];
      const int k = pool[static_cast<std::size_t>(rng.uniformInt(0, n - 1))];
      if (i == j || j == k || i == k) continue;
      if (spread(p_before_B, i, j, k) < config.min_sample_spread) continue;
      const std::vector<int> sample{i, j, k};
      const Points from = rows(p_before_B, sample), to = rows(p_after_B, sample);
      const Eigen::Isometry3d X = config.planar_hypotheses ? fitPlanar(from, to) : fitRigid(from, to);
      std::vector<int> in = inliersOf(X, p_before_B, p_after_B, pool, thr2);
      if (in.size() > best_inliers.size()) best_inliers = std::move(in);
    }
    if (static_cast<int>(best_inliers.size()) < config.min_inliers) break;

    // Refit on all inliers, then collect the inliers of the refit once more.
    RigidCandidate c;
    c.motion_B = fitRigid(rows(p_before_B, best_inliers), rows(p_after_B, best_inliers));
    std::vector<int> in = inliersOf(c.motion_B, p_before_B, p_after_B, pool, thr2);
    if (static_cast<int>(in.size()) >= config.min_inliers) {
      c.motion_B = fitRigid(rows(p_before_B, in), rows(p_after_B, in));
      best_inliers = std::move(in);
    }
    c.num_inliers = static_cast<int>(best_inliers.size());
    candidates.push_back(c);

    // Remove this round's inliers and look for the next motion in what is left.
    std::vector<int> rest;
    std::size_t b = 0;
    for (int i : pool) {
      while (b < best_inliers.size() && best_inliers[b] < i) ++b;
      if (b < best_inliers.size() && best_inliers[b] == i) continue;
      rest.push_back(i);
    }
    pool = std::move(rest);
  }
  return candidates;
}

}  // namespace singulate::perception
