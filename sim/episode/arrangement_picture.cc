#include "sim/episode/arrangement_picture.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "sim/render/kinect_renderer.h"
#include "sim/world/scene_camera.h"

namespace singulate::sim {
namespace {

constexpr double kCameraHeightM = 1.0;  // above the table; far enough that the items' heights barely skew them
constexpr int kMaxSidePx = 2000;        // bounds the render for a large arrangement grid

// Camera optical frame C straight above `centre_B`, looking down: z_C = -z_B, image
// up = +x_B (away from the robot), image right = -y_B (the robot's right).
Eigen::Isometry3d topDownCamera(const Eigen::Vector3d& centre_B) {
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R_BC;
  R_BC.col(0) = -Eigen::Vector3d::UnitY();
  R_BC.col(1) = -Eigen::Vector3d::UnitX();
  R_BC.col(2) = -Eigen::Vector3d::UnitZ();
  X_BC.linear() = R_BC;
  X_BC.translation() = centre_B + Eigen::Vector3d(0, 0, kCameraHeightM);
  return X_BC;
}

cv::Point project(const CameraIntrinsics& k, const Eigen::Isometry3d& X_BC, const Eigen::Vector3d& p_B) {
  const Eigen::Vector2d pixel = singulate::project(k, X_BC.inverse() * p_B);
  return {static_cast<int>(std::lround(pixel.x())), static_cast<int>(std::lround(pixel.y()))};
}

// Text centred on `at`, white on a black outline so it reads on any item colour.
void centredLabel(cv::Mat* image, const std::string& text, cv::Point at, double scale, int thickness) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  const cv::Point origin(at.x - size.width / 2, at.y + size.height / 2);
  cv::putText(*image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), thickness + 3, cv::LINE_AA);
  cv::putText(*image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), thickness, cv::LINE_AA);
}

}  // namespace

cv::Mat drawArrangement(const Scene& scene, const std::vector<Eigen::Vector2d>& slots_B, double spacing_m,
                        const std::vector<int>& labelled_ids) {
  const TableSpec& t = scene.spec().table;
  Eigen::Vector2d lo = slots_B.empty() ? t.centre : slots_B.front(), hi = lo;
  for (const Eigen::Vector2d& s : slots_B) {
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  }
  lo.array() -= spacing_m;
  hi.array() += spacing_m;
  // Image right is -y_B, image down is -x_B.
  const Eigen::Vector2d extent_B = hi - lo;
  CameraIntrinsics k;
  k.width = std::clamp(static_cast<int>(std::lround(extent_B.y() * kArrangementPixelsPerMetre)), 64, kMaxSidePx);
  k.height = std::clamp(static_cast<int>(std::lround(extent_B.x() * kArrangementPixelsPerMetre)), 64, kMaxSidePx);
  const double scale = std::min(k.width / extent_B.y(), k.height / extent_B.x());  // px per metre at the table
  k.fx = k.fy = scale * kCameraHeightM;
  k.cx = 0.5 * k.width - 0.5;
  k.cy = 0.5 * k.height - 0.5;
  k.min_range = 0.1;
  k.max_range = 5.0;
  const Eigen::Vector3d centre_B(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), t.height);
  const Eigen::Isometry3d X_BC = topDownCamera(centre_B);

  KinectRenderer renderer(k);
  addTableAndFloor(&renderer, t);
  const World& world = scene.world();
  for (int id = 1; id <= world.itemCount(); ++id) {
    for (const TriMesh& part : world.itemType(id).parts) {
      renderer.setPose(renderer.addInstance(renderer.addMesh(part), static_cast<std::uint16_t>(id)),
                       world.item(id).X_BM);
    }
  }
  cv::Mat image = renderer.render(X_BC).rgb;

  for (const Eigen::Vector2d& s : slots_B) {
    const cv::Point c = project(k, X_BC, Eigen::Vector3d(s.x(), s.y(), t.height));
    cv::drawMarker(image, c, cv::Scalar(90, 90, 90), cv::MARKER_CROSS, 10, 1, cv::LINE_AA);
  }
  for (int id : labelled_ids) {
    if (id < 1 || id > world.itemCount()) continue;
    const ItemState& item = world.item(id);
    const cv::Point c = project(k, X_BC, item.X_BM.translation());
    centredLabel(&image, std::to_string(id), c + cv::Point(0, -8), 0.7, 2);
    centredLabel(&image, item.type, c + cv::Point(0, 14), 0.4, 1);
  }
  return image;
}

void writeArrangementPicture(const Scene& scene, const std::vector<Eigen::Vector2d>& slots_B, double spacing_m,
                             const std::vector<int>& labelled_ids, const std::filesystem::path& path) {
  const cv::Mat image = drawArrangement(scene, slots_B, spacing_m, labelled_ids);
  if (!cv::imwrite(path.string(), image)) throw InputError(path.string(), "--out", "cannot write the picture");
}

}  // namespace singulate::sim
