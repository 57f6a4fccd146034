#include "perception/segmentation.h"

#include <fmt/format.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/euclidean_cluster_comparator.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/organized_connected_component_segmentation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "common/yaml_fields.h"
#include "frame/point_cloud.h"

namespace singulate::perception {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Fits a plane to points by least squares (normal = smallest principal axis), normal up.
TablePlane fitPlaneLeastSquares(const CloudXYZRGB& cloud, const std::vector<int>& indices) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : indices) mean += cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d d = cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.z() < 0) n = -n;
  return TablePlane{n, -n.dot(mean)};
}

// RANSAC for the table: near-horizontal planes only (the camera pose is known, so the
// table normal is close to +z). Our own loop rather than pcl::SACSegmentation, whose
// boost generator is seeded with a fixed 12345 or the clock and cannot take our seed;
// hypotheses are scored on a seeded subsample to keep it cheap on 300k-point frames.
bool fitTablePlane(const CloudXYZRGB& cloud, const std::vector<int>& cropped, const SegmentationConfig& config,
                   RandomGenerator& rng, TablePlane* plane) {
  const auto n_cropped = static_cast<std::int64_t>(cropped.size());
  if (n_cropped < 3) return false;
  const int n_sample = static_cast<int>(std::min<std::int64_t>(config.plane_sample_points, n_cropped));
  std::vector<Eigen::Vector3f> sample(static_cast<std::size_t>(n_sample));
  for (auto& p : sample) {
    p = cloud[static_cast<std::size_t>(cropped[static_cast<std::size_t>(rng.uniformInt(0, n_cropped - 1))])]
            .getVector3fMap();
  }
  const double cos_max_tilt = std::cos(config.plane_max_tilt_deg * kDegToRad);
  const double thr = config.plane_distance_threshold;
  const float thr_f = static_cast<float>(thr);

  int best_count = 0;
  TablePlane best;
  for (int it = 0; it < config.plane_iterations; ++it) {
    // Minimal sample: three points spanning a near-horizontal plane.
    const Eigen::Vector3d pa = sample[static_cast<std::size_t>(rng.uniformInt(0, n_sample - 1))].cast<double>();
    const Eigen::Vector3d pb = sample[static_cast<std::size_t>(rng.uniformInt(0, n_sample - 1))].cast<double>();
    const Eigen::Vector3d pc = sample[static_cast<std::size_t>(rng.uniformInt(0, n_sample - 1))].cast<double>();
    Eigen::Vector3d n = (pb - pa).cross(pc - pa);
    const double norm = n.norm();
    if (norm < 1e-9) continue;
    n /= norm;
    if (n.z() < 0) n = -n;
    if (n.z() < cos_max_tilt) continue;
    const double d = -n.dot(pa);
    const Eigen::Vector3f n_f = n.cast<float>();
    const float d_f = static_cast<float>(d);
    int count = 0;
    for (const Eigen::Vector3f& p : sample) count += std::abs(n_f.dot(p) + d_f) < thr_f;
    if (count > best_count) {
      best_count = count;
      best = TablePlane{n, d};
    }
  }
  if (best_count < 3) return false;

  // Refine by least squares on the hypothesis' inliers, keeping the tilt constraint. A
  // regular subsample of ~20k points is as good as all of them and ten times cheaper.
  std::vector<int> inliers;
  const Eigen::Vector3f n_f = best.normal_B.cast<float>();
  const float d_f = static_cast<float>(best.offset);
  const std::size_t stride = std::max<std::size_t>(1, cropped.size() / 20000);
  for (std::size_t k = 0; k < cropped.size(); k += stride) {
    const int i = cropped[k];
    if (std::abs(n_f.dot(cloud[static_cast<std::size_t>(i)].getVector3fMap()) + d_f) < thr_f) inliers.push_back(i);
  }
  const TablePlane refined = fitPlaneLeastSquares(cloud, inliers);
  *plane = refined.normal_B.z() >= cos_max_tilt ? refined : best;
  return true;
}

std::vector<std::vector<int>> clusterOrganized(const CloudXYZRGB& foreground, const std::vector<int>& fg_indices,
                                               const SegmentationConfig& config) {
  // Run on the foreground's bounding box only: the pile covers a fraction of the image.
  const auto width = static_cast<int>(foreground.width);
  int u_min = width, u_max = -1, v_min = std::numeric_limits<int>::max(), v_max = -1;
  for (int i : fg_indices) {
    const int u = i % width, v = i / width;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  const int w = u_max - u_min + 1, h = v_max - v_min + 1;
  auto box = std::make_shared<CloudXYZRGB>(static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h));
  box->is_dense = false;
  for (int v = 0; v < h; ++v) {
    std::copy_n(&foreground[static_cast<std::size_t>(v + v_min) * width + u_min], w,
                &(*box)[static_cast<std::size_t>(v) * w]);
  }

  auto comparator = std::make_shared<pcl::EuclideanClusterComparator<pcl::PointXYZRGB, pcl::Label>>();
  comparator->setInputCloud(box);  // the segmenter does not pass its cloud on
  comparator->setDistanceThreshold(static_cast<float>(config.cluster_tolerance), false);
  pcl::OrganizedConnectedComponentSegmentation<pcl::PointXYZRGB, pcl::Label> segmenter(comparator);
  segmenter.setInputCloud(box);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> label_indices;
  segmenter.segment(labels, label_indices);
  std::vector<std::vector<int>> clusters;
  for (const pcl::PointIndices& c : label_indices) {
    const auto n = static_cast<int>(c.indices.size());
    if (n < config.min_cluster_points || n > config.max_cluster_points) continue;
    // Background pixels (NaN) share one label too; skip it.
    if (!std::isfinite((*box)[static_cast<std::size_t>(c.indices.front())].x)) continue;
    std::vector<int> full;
    full.reserve(c.indices.size());
    for (int j : c.indices) full.push_back((j / w + v_min) * width + j % w + u_min);
    clusters.push_back(std::move(full));
  }
  return clusters;
}

std::vector<std::vector<int>> clusterEuclidean(const CloudXYZRGB::Ptr& cloud, const std::vector<int>& foreground,
                                               const SegmentationConfig& config) {
  auto indices = std::make_shared<pcl::Indices>(foreground.begin(), foreground.end());
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZRGB>>();
  tree->setInputCloud(cloud, indices);
  pcl::EuclideanClusterExtraction<pcl::PointXYZRGB> extraction;
  extraction.setClusterTolerance(config.cluster_tolerance);
  extraction.setMinClusterSize(static_cast<pcl::uindex_t>(config.min_cluster_points));
  extraction.setMaxClusterSize(static_cast<pcl::uindex_t>(config.max_cluster_points));
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  extraction.setIndices(indices);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  std::vector<std::vector<int>> clusters;
  for (const pcl::PointIndices& c : found) clusters.emplace_back(c.indices.begin(), c.indices.end());
  return clusters;
}

// Whether a cluster is big and wide enough to be an item: its seen area (each point covers
// range^2 / (fx fy) facing the camera) and its spread across its narrowest direction on the
// table (4 standard deviations of the points projected on the plane).
bool isItemSized(const CloudXYZRGB& cloud, const std::vector<int>& indices, const Eigen::Vector3f& camera_B,
                 const TablePlane& table, double pixel_solid_angle, const SegmentationConfig& config) {
  double area_m2 = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sum_sq = Eigen::Matrix2d::Zero();
  const Eigen::Vector3d n = table.normal_B;
  for (int i : indices) {
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
    area_m2 += static_cast<double>((p - camera_B).squaredNorm()) * pixel_solid_angle;
    const Eigen::Vector3d q = p.cast<double>();
    const Eigen::Vector2d xy = (q - table.height(q) * n).head<2>();
    sum += xy;
    sum_sq += xy * xy.transpose();
  }
  if (area_m2 < config.min_cluster_area_m2) return false;
  const auto count = static_cast<double>(indices.size());
  const Eigen::Vector2d mean = sum / count;
  const Eigen::Matrix2d covariance = sum_sq / count - mean * mean.transpose();
  const double narrow_variance = std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(covariance).eigenvalues()(0));
  return 4.0 * std::sqrt(narrow_variance) >= config.min_cluster_width_m;
}

SpatialUnit makeUnit(const CloudXYZRGB& cloud, std::vector<int> indices, const TablePlane& table) {
  std::sort(indices.begin(), indices.end());
  SpatialUnit unit;
  const auto n = static_cast<Eigen::Index>(indices.size());
  unit.points_B.resize(n, 3);
  unit.colors_rgb.resize(n, 3);
  std::vector<cv::Point2f> projected(indices.size());
  Eigen::Vector3d sum_rgb = Eigen::Vector3d::Zero(), sum_rgb2 = Eigen::Vector3d::Zero();
  double max_height = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const pcl::PointXYZRGB& q = cloud[static_cast<std::size_t>(indices[static_cast<std::size_t>(i)])];
    const Eigen::Vector3d p(q.x, q.y, q.z);
    unit.points_B.row(i) = p.transpose();
    unit.colors_rgb.row(i) << q.r, q.g, q.b;
    const Eigen::Vector3d rgb(q.r, q.g, q.b);
    sum_rgb += rgb;
    sum_rgb2 += rgb.cwiseProduct(rgb);
    // Project onto the table plane for the footprint.
    const double h = table.height(p);
    max_height = std::max(max_height, h);
    const Eigen::Vector3d on_plane = p - h * table.normal_B;
    projected[static_cast<std::size_t>(i)] = cv::Point2f(static_cast<float>(on_plane.x()), static_cast<float>(on_plane.y()));
  }
  unit.pixel_indices = std::move(indices);
  unit.centroid_B = unit.points_B.colwise().mean().transpose();
  unit.mean_rgb = sum_rgb / static_cast<double>(n);
  unit.stddev_rgb = (sum_rgb2 / static_cast<double>(n) - unit.mean_rgb.cwiseProduct(unit.mean_rgb)).cwiseMax(0.0).cwiseSqrt();
  unit.height_m = max_height;
  std::vector<cv::Point2f> hull;
  cv::convexHull(projected, hull, /*clockwise=*/false);
  // cv::convexHull's orientation flag assumes y down; make the polygon CCW in (x, y).
  double signed_area = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const cv::Point2f& a = hull[i];
    const cv::Point2f& b = hull[(i + 1) % hull.size()];
    signed_area += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
  }
  if (signed_area < 0) std::reverse(hull.begin(), hull.end());
  for (const cv::Point2f& h : hull) unit.footprint_B.emplace_back(h.x, h.y);
  unit.footprint_area_m2 = 0.5 * std::abs(signed_area);
  return unit;
}

}  // namespace

void SegmentationConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.check(workspace_min_B.cwiseAbs().maxCoeff() <= 5 && workspace_max_B.cwiseAbs().maxCoeff() <= 5, "workspace_min_B",
          "workspace corners must be within 5 m of the robot base on every axis");
  for (int i = 0; i < 3; ++i) {
    s.check(workspace_min_B[i] < workspace_max_B[i], "workspace_max_B",
            fmt::format("must exceed workspace_min_B on every axis; axis {} has min {} and max {}", "xyz"[i],
                        workspace_min_B[i], workspace_max_B[i]));
  }
  s.checkRange(plane_distance_threshold, 0.0001, 0.1, "plane_distance_threshold", "m");
  s.checkRange(plane_iterations, 1, 10000, "plane_iterations");
  s.checkRange(plane_sample_points, 3, 100000, "plane_sample_points");
  s.check(plane_max_tilt_deg > 0 && plane_max_tilt_deg < 90, "plane_max_tilt_deg",
          fmt::format("must be in (0, 90), got {}", plane_max_tilt_deg));
  s.check(plane_min_inlier_fraction > 0 && plane_min_inlier_fraction <= 1, "plane_min_inlier_fraction",
          fmt::format("must be in (0, 1], got {}", plane_min_inlier_fraction));
  s.checkRange(min_height_above_plane, 0, 0.1, "min_height_above_plane", "m");
  s.checkRange(cluster_tolerance, 0.001, 0.05, "cluster_tolerance", "m");
  s.checkRange(min_cluster_points, 1, 1000000, "min_cluster_points");
  s.check(min_cluster_area_m2 >= 0 && min_cluster_area_m2 <= 0.1, "min_cluster_area_m2",
          fmt::format("must be in [0, 0.1] square metres, got {}", min_cluster_area_m2));
  s.check(min_cluster_width_m >= 0 && min_cluster_width_m <= 0.1, "min_cluster_width_m",
          fmt::format("must be in [0, 0.1] m, got {}", min_cluster_width_m));
  s.checkRange(workspace_edge_margin_m, 0, 0.1, "workspace_edge_margin_m", "m");
  s.check(max_cluster_points >= min_cluster_points && max_cluster_points <= (1 << 24), "max_cluster_points",
          fmt::format("must be in [min_cluster_points = {}, 2^24], got {}", min_cluster_points, max_cluster_points));
}

std::string toString(SegmentationStatus status) {
  return status == SegmentationStatus::kOk ? "ok" : "no_table_plane";
}

void checkFrame(const Frame& frame, const std::string& source) {
  const CameraIntrinsics& k = frame.intrinsics;
  Problems p;
  p.check(!frame.rgb.empty() && frame.rgb.type() == CV_8UC3, source, "rgb", "missing or not 8-bit 3-channel");
  p.check(!frame.depth.empty() && frame.depth.type() == CV_16UC1, source, "depth", "missing or not 16-bit 1-channel");
  p.throwIfAny();
  p.check(frame.rgb.cols == k.width && frame.rgb.rows == k.height, source, "rgb",
          fmt::format("is {}x{} but the camera is {}x{}", frame.rgb.cols, frame.rgb.rows, k.width, k.height));
  p.check(frame.depth.cols == k.width && frame.depth.rows == k.height, source, "depth",
          fmt::format("is {}x{} but the camera is {}x{}", frame.depth.cols, frame.depth.rows, k.width, k.height));
  p.check(frame.depth_scale > 0, source, "depth_scale", fmt::format("must be positive, got {}", frame.depth_scale));
  k.validate(&p, source, "camera");
  p.throwIfAny();
}

SegmentationResult segmentScene(const Frame& frame, const SegmentationConfig& config, RandomGenerator& rng) {
  Problems problems;
  config.validate(&problems, "<config>", "segmentation");
  problems.throwIfAny();
  checkFrame(frame, "<frame>");

  SegmentationResult result;
  result.scene.width = frame.intrinsics.width;
  result.scene.height = frame.intrinsics.height;
  result.scene.workspace_min_B = config.workspace_min_B.head<2>();
  result.scene.workspace_max_B = config.workspace_max_B.head<2>();
  result.scene.camera_B = frame.X_BC.translation();
  const CloudXYZRGB::Ptr cloud = organizedCloud(frame);

  // Crop to the workspace box above the table.
  const Eigen::Vector3f lo = config.workspace_min_B.cast<float>(), hi = config.workspace_max_B.cast<float>();
  std::vector<int> cropped;
  cropped.reserve(cloud->size() / 2);
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const pcl::PointXYZRGB& q = (*cloud)[i];
    if (!std::isfinite(q.x)) continue;
    if (q.x < lo.x() || q.y < lo.y() || q.z < lo.z() || q.x > hi.x() || q.y > hi.y() || q.z > hi.z()) continue;
    cropped.push_back(static_cast<int>(i));
  }
  result.cropped_points = static_cast<int>(cropped.size());
  if (cropped.empty()) {
    throw InputError("<frame>", "depth",
                     fmt::format("empty cloud: no valid depth reading inside the workspace box [{:.3f}, {:.3f}, {:.3f}] .. "
                                 "[{:.3f}, {:.3f}, {:.3f}] m (base frame)",
                                 lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()));
  }

  // Find the table plane; too few inliers means there is no table in view.
  TablePlane table;
  const bool found = fitTablePlane(*cloud, cropped, config, rng, &table);
  // One pass over the cropped points: plane inliers, and what stands above the table.
  int inliers = 0;
  std::vector<int> fg_indices;
  std::vector<char> keep(cloud->size(), 0);
  if (found) {
    const Eigen::Vector3f n = table.normal_B.cast<float>();
    const auto d = static_cast<float>(table.offset);
    const auto thr = static_cast<float>(config.plane_distance_threshold);
    const auto min_h = static_cast<float>(config.min_height_above_plane);
    for (int i : cropped) {
      const float h = n.dot((*cloud)[static_cast<std::size_t>(i)].getVector3fMap()) + d;
      inliers += std::abs(h) < thr;
      if (h > min_h) {
        keep[static_cast<std::size_t>(i)] = 1;
        fg_indices.push_back(i);
      }
    }
  }
  result.plane_inliers = inliers;
  const double fraction = static_cast<double>(inliers) / static_cast<double>(cropped.size());
  if (!found || fraction < config.plane_min_inlier_fraction) {
    result.status = SegmentationStatus::kNoTablePlane;
    result.reason = fmt::format(
        "no table plane: the best near-horizontal plane (tilt <= {} deg) holds {:.1f}% of the {} cropped points, "
        "need {:.1f}%",
        config.plane_max_tilt_deg, 100.0 * fraction, cropped.size(), 100.0 * config.plane_min_inlier_fraction);
    return result;
  }
  result.scene.table = table;

  // Blank everything else in place (the cloud is ours): clustering sees only the foreground.
  const CloudXYZRGB::Ptr& foreground = cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < foreground->size(); ++i) {
    if (!keep[i]) (*foreground)[i].x = (*foreground)[i].y = (*foreground)[i].z = nan;
  }
  result.foreground_points = static_cast<int>(fg_indices.size());
  if (fg_indices.empty()) return result;

  // Cluster into spatial units.
  std::vector<std::vector<int>> clusters = config.clustering == ClusteringMethod::kOrganized
                                               ? clusterOrganized(*foreground, fg_indices, config)
                                               : clusterEuclidean(foreground, fg_indices, config);
  // Too small or too thin for an item at its range: noise, a fragment or a sliver.
  const Eigen::Vector3f camera_B = frame.X_BC.translation().cast<float>();
  const double pixel_solid_angle = 1.0 / (frame.intrinsics.fx * frame.intrinsics.fy);
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                [&](const std::vector<int>& c) {
                                  return !isItemSized(*foreground, c, camera_B, table, pixel_solid_angle, config);
                                }),
                 clusters.end());
  for (auto& c : clusters) std::sort(c.begin(), c.end());
  std::sort(clusters.begin(), clusters.end(), [](const auto& a, const auto& b) { return a.front() < b.front(); });
  const Eigen::Array2d lo_xy = config.workspace_min_B.head<2>().array() + config.workspace_edge_margin_m;
  const Eigen::Array2d hi_xy = config.workspace_max_B.head<2>().array() - config.workspace_edge_margin_m;
  for (auto& c : clusters) {
    SpatialUnit& unit = result.scene.units.emplace_back(makeUnit(*foreground, std::move(c), table));
    unit.id = static_cast<int>(result.scene.units.size());
    for (Eigen::Index i = 0; i < unit.points_B.rows() && !unit.cut_by_workspace; ++i) {
      const Eigen::Array2d p = unit.points_B.row(i).head<2>().transpose().array();
      unit.cut_by_workspace = (p < lo_xy).any() || (p > hi_xy).any();
    }
  }
  return result;
}

}  // namespace singulate::perception
