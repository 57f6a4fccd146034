#pragma once
// The PR2's head Kinect looking at a Scene: mirrors the world's bodies into a
// KinectRenderer (meshes uploaded once; each capture only updates poses) and
// turns renders into noisy Frames. The camera pose comes from the simulated
// head, so torso lift and head pan/tilt move the view.

#include <cstdint>
#include <memory>
#include <vector>

#include "common/random.h"
#include "frame/frame.h"
#include "sim/render/kinect_renderer.h"
#include "sim/world/scene.h"

namespace singulate::sim {

/// Adds the table slab and the floor to `renderer` as background (label 0), in their
/// colours and poses of `table`.
void addTableAndFloor(KinectRenderer* renderer, const TableSpec& table);

class SceneCamera {
 public:
  /// The optical frame the Kinect renders from.
  static constexpr const char* kOpticalFrame = "head_mount_kinect_rgb_optical_frame";

  /// Uploads the table, the floor, the robot's visual geometry and every item.
  /// `robot_label` is the label of robot pixels: 0 (background) for frames the
  /// core sees; tests use another value to find the robot in the image.
  explicit SceneCamera(Scene& scene, std::uint16_t robot_label = 0);

  /// Renders the current world state with the scenario's noise model; all noise
  /// is drawn from `rng`.
  Frame capture(RandomGenerator& rng);
  /// Renders without noise (depth rounded to millimetres).
  Frame captureIdeal();
  /// Camera optical frame C in the base frame B, from the simulated head.
  Eigen::Isometry3d X_BC() const;
  const KinectRenderer& renderer() const { return *renderer_; }

 private:
  void updatePoses();
  Scene& scene_;
  std::unique_ptr<KinectRenderer> renderer_;
  struct RobotVisual {
    int instance;
    int link;
    Eigen::Isometry3d X_LG;  ///< visual geometry in its link frame
  };
  std::vector<RobotVisual> robot_visuals_;
  std::vector<std::vector<int>> item_instances_;  ///< per item id - 1: one instance per mesh part
};

/// Distinct item labels present in a label image (sorted).
std::vector<std::uint16_t> visibleLabels(const cv::Mat& labels);

}  // namespace singulate::sim
