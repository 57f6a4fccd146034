#include "perception/motion_refinement.h"

#include <fmt/format.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>
#include <pcl/registration/transformation_estimation_svd.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/yaml_fields.h"

namespace singulate::perception {
namespace {

using Point = pcl::PointXYZ;
using Cloud = pcl::PointCloud<Point>;
using Icp = pcl::IterativeClosestPoint<Point, Point, double>;

Cloud::Ptr cloudOf(const SpatialUnit& unit) {
  Cloud::Ptr cloud(new Cloud);
  cloud->resize(static_cast<std::size_t>(unit.size()));
  for (int i = 0; i < unit.size(); ++i) {
    Point& p = (*cloud)[static_cast<std::size_t>(i)];
    p.x = static_cast<float>(unit.points_B(i, 0));
    p.y = static_cast<float>(unit.points_B(i, 1));
    p.z = static_cast<float>(unit.points_B(i, 2));
  }
  return cloud;
}

// Fewer ICP pairs than this do not constrain a rigid motion against noise.
constexpr std::size_t kMinIcpPoints = 10;

}  // namespace

void MotionRefinementConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.check(max_tilt_deg >= 0 && max_tilt_deg <= 90, "max_tilt_deg",
          fmt::format("must be in [0, 90], got {}", max_tilt_deg));
  s.check(icp_iterations >= 0 && icp_iterations <= 200, "icp_iterations",
          fmt::format("must be in [0, 200], got {}", icp_iterations));
  s.check(max_correspondence_m > 0 && max_correspondence_m <= 0.1, "max_correspondence_m",
          fmt::format("must be in (0, 0.1], got {}", max_correspondence_m));
  s.check(voxel_m == 0 || (voxel_m >= 0.0005 && voxel_m <= 0.05), "voxel_m",
          fmt::format("must be 0 or in [0.0005, 0.05], got {}", voxel_m));
  s.check(refine_top >= 0 && refine_top <= 20, "refine_top", fmt::format("must be in [0, 20], got {}", refine_top));
  s.check(yaw_scan_deg >= 0 && yaw_scan_deg <= 45, "yaw_scan_deg",
          fmt::format("must be in [0, 45], got {}", yaw_scan_deg));
  // At least 0.1 degrees a step bounds a scan to 901 motions.
  s.check(yaw_scan_step_deg >= 0.1 && yaw_scan_step_deg <= 45, "yaw_scan_step_deg",
          fmt::format("must be in [0.1, 45], got {}", yaw_scan_step_deg));
  s.check(yaw_scan_min_gain >= 0 && yaw_scan_min_gain <= 2, "yaw_scan_min_gain",
          fmt::format("must be in [0, 2], got {}", yaw_scan_min_gain));
}

double tiltDeg(const Eigen::Isometry3d& motion) {
  const double c = std::clamp((motion.linear() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

double yawOf(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  double yaw = 2.0 * std::atan2(q.z(), q.w());
  if (yaw > M_PI) yaw -= 2.0 * M_PI;
  if (yaw <= -M_PI) yaw += 2.0 * M_PI;
  return yaw;
}

Eigen::Isometry3d planarPart(const Eigen::Isometry3d& motion, const Eigen::Vector3d& pivot_B) {
  Eigen::Isometry3d planar = Eigen::Isometry3d::Identity();
  planar.linear() = Eigen::AngleAxisd(yawOf(motion.linear()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  planar.translation() = motion * pivot_B - planar.linear() * pivot_B;
  return planar;
}

Eigen::Isometry3d withinTilt(const Eigen::Isometry3d& motion, const Eigen::Vector3d& pivot_B, double max_tilt_deg) {
  return tiltDeg(motion) <= max_tilt_deg ? motion : planarPart(motion, pivot_B);
}

struct MotionRefiner::Impl {
  MotionRefinementConfig config;
  Eigen::Vector3d pivot_B = Eigen::Vector3d::Zero();
  Cloud::Ptr source, target;
  pcl::search::KdTree<Point>::Ptr target_tree;  // built once, shared by both stages and every candidate
  std::unique_ptr<Icp> planar, rigid;

  std::unique_ptr<Icp> makeIcp(bool planar_stage) const {
    auto icp = std::make_unique<Icp>();
    if (planar_stage) {
      icp->setTransformationEstimation(
          std::make_shared<pcl::registration::TransformationEstimation2D<Point, Point, double>>());
    } else {
      icp->setTransformationEstimation(
          std::make_shared<pcl::registration::TransformationEstimationSVD<Point, Point, double>>());
    }
    icp->setMaximumIterations(config.icp_iterations);
    icp->setMaxCorrespondenceDistance(config.max_correspondence_m);
    icp->setTransformationEpsilon(1e-10);
    icp->setEuclideanFitnessEpsilon(1e-12);
    icp->setInputSource(source);
    icp->setInputTarget(target);
    icp->setSearchMethodTarget(target_tree, /*force_no_recompute=*/true);
    return icp;
  }

  // One ICP run from `start`; nullopt when it found too few pairs (ICP needs three) to go on.
  std::optional<Eigen::Isometry3d> run(Icp& icp, const Eigen::Isometry3d& start) const {
    Cloud aligned;
    icp.align(aligned, start.matrix());
    if (!icp.hasConverged()) return std::nullopt;
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.matrix() = icp.getFinalTransformation();
    // Re-orthonormalise: the estimates are composed in double, but the planar one's angle is a float.
    out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
    return out;
  }
};

MotionRefiner::MotionRefiner(const SpatialUnit& before, const SpatialUnit& after, const MotionRefinementConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Problems problems;
  config.validate(&problems, "<config>", "refinement");
  problems.throwIfAny();
  Impl& m = *impl_;
  m.config = config;
  m.pivot_B = before.centroid_B;
  if (config.icp_iterations == 0 || before.size() < static_cast<int>(kMinIcpPoints) ||
      after.size() < static_cast<int>(kMinIcpPoints)) {
    return;
  }
  m.source = cloudOf(before);
  m.target = cloudOf(after);
  if (config.voxel_m > 0) {
    // The point nearest each voxel's centre: real points, evenly spread.
    Cloud::Ptr thinned(new Cloud);
    pcl::UniformSampling<Point> grid;
    grid.setInputCloud(m.source);
    grid.setRadiusSearch(config.voxel_m);
    grid.filter(*thinned);
    if (thinned->size() >= kMinIcpPoints) m.source = thinned;
  }
  m.target_tree.reset(new pcl::search::KdTree<Point>);
  m.target_tree->setInputCloud(m.target);
  m.planar = m.makeIcp(true);
  if (config.max_tilt_deg > 0) m.rigid = m.makeIcp(false);
}

MotionRefiner::~MotionRefiner() = default;

Eigen::Isometry3d MotionRefiner::constrain(const Eigen::Isometry3d& motion_B) const {
  return withinTilt(motion_B, impl_->pivot_B, impl_->config.max_tilt_deg);
}

Eigen::Isometry3d MotionRefiner::refine(const Eigen::Isometry3d& motion_B) const {
  const Impl& m = *impl_;
  // The planar stage starts from the planar part: it can only turn about z.
  Eigen::Isometry3d best = planarPart(motion_B, m.pivot_B);
  if (!m.planar) return constrain(motion_B);
  if (const auto planar = m.run(*m.planar, best)) best = *planar;
  if (m.rigid) {
    if (const auto rigid = m.run(*m.rigid, best); rigid && tiltDeg(*rigid) <= m.config.max_tilt_deg) best = *rigid;
  }
  return best;
}

}  // namespace singulate::perception
