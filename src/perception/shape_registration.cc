#include "perception/shape_registration.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "common/yaml_fields.h"

namespace singulate::perception {
namespace {

struct Frame3 {
  Eigen::Vector3d centroid;
  Eigen::Matrix3d axes;  // columns: principal axes, largest variance first, right-handed
};

Frame3 principalFrame(const Eigen::Matrix<double, Eigen::Dynamic, 3>& points) {
  Frame3 f;
  f.centroid = points.colwise().mean().transpose();
  const Eigen::Matrix<double, Eigen::Dynamic, 3> centred = points.rowwise() - f.centroid.transpose();
  const Eigen::Matrix3d cov = centred.transpose() * centred / static_cast<double>(points.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  // Eigen sorts ascending; reverse so column 0 is the main axis.
  f.axes.col(0) = eig.eigenvectors().col(2);
  f.axes.col(1) = eig.eigenvectors().col(1);
  f.axes.col(2) = f.axes.col(0).cross(f.axes.col(1));
  return f;
}

// Rotation by a uniformly random axis and an angle uniform in [0, max_rad].
Eigen::Matrix3d randomRotation(RandomGenerator& rng, double max_rad) {
  Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
  if (axis.norm() < 1e-12) axis = Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(rng.uniform(0.0, max_rad), axis.normalized()).toRotationMatrix();
}

}  // namespace

void ShapeRegistrationConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.checkRange(yaw_candidates, 0, 360, "yaw_candidates");
  s.checkRange(num_perturbations, 0, 200, "num_perturbations");
  s.check(max_perturbation_deg >= 0 && max_perturbation_deg <= 90, "max_perturbation_deg",
          fmt::format("must be in [0, 90], got {}", max_perturbation_deg));
  s.checkRange(max_candidates, 1, 20, "max_candidates");
}

std::vector<RigidCandidate> shapeCandidates(const SpatialUnit& before, const SpatialUnit& after,
                                            const DenseChecker& checker, const MotionRefiner& refiner,
                                            const ShapeRegistrationConfig& config, RandomGenerator& rng) {
  Problems problems;
  config.validate(&problems, "<config>", "shape");
  problems.throwIfAny();
  if (before.size() < 3 || after.size() < 3) return {};
  const Frame3 fb = principalFrame(before.points_B), fa = principalFrame(after.points_B);

  auto candidate = [&](const Eigen::Matrix3d& R) {
    RigidCandidate c;
    c.source = CandidateSource::kShape;
    c.motion_B.linear() = R;
    c.motion_B.translation() = fa.centroid - R * fb.centroid;
    c.motion_B = refiner.constrain(c.motion_B);
    c.dense_score = checker.score(c.motion_B);
    return c;
  };

  // Reference alignments: the principal axes are known up to sign, four proper rotations;
  // and turns about the normal, for shapes without in-plane axes.
  std::vector<RigidCandidate> all;
  const double signs[4][3] = {{1, 1, 1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}};
  for (const auto& s : signs) {
    const Eigen::Matrix3d S = Eigen::Vector3d(s[0], s[1], s[2]).asDiagonal();
    all.push_back(candidate(fa.axes * S * fb.axes.transpose()));
  }
  for (int k = 0; k < config.yaw_candidates; ++k) {
    const double yaw = 2 * M_PI * k / config.yaw_candidates;
    all.push_back(candidate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix()));
  }
  const RigidCandidate reference =
      *std::max_element(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.dense_score < b.dense_score; });

  // Small random rotations about the after centroid, from the best reference.
  const double max_rad = config.max_perturbation_deg * M_PI / 180.0;
  for (int i = 0; i < config.num_perturbations; ++i) {
    all.push_back(candidate(randomRotation(rng, max_rad) * reference.motion_B.linear()));
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.dense_score > b.dense_score; });
  if (static_cast<int>(all.size()) > config.max_candidates) all.resize(static_cast<std::size_t>(config.max_candidates));
  return all;
}

}  // namespace singulate::perception
