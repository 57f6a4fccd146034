#pragma once
// The Kinect (v1) noise model: turns the renderer's ideal images into the Frame a
// real head Kinect would give (depth in millimetres with its noise, quantisation
// and holes; slightly noisy colour). Seeded, and switchable off.
//
// Published figures (see kinect_noise.cc for where each is used):
//  - axial noise, Nguyen, Izadi & Lovell, "Modeling Kinect Sensor Noise for
//    Improved 3D Reconstruction and Tracking", 3DIMPVT 2012:
//    sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + (0.0001 / sqrt(z)) theta^2 / (pi/2 - theta)^2  [m]
//    (1.9 mm at 1 m, 6.1 mm at 2 m for frontal surfaces); lateral sigma_L = 0.8 px.
//  - disparity quantisation, Khoshelham & Elberink, "Accuracy and Resolution of
//    Kinect Depth Data for Indoor Mapping Applications", Sensors 2012:
//    Z = f b / d with d in steps of 1/8 px and b = 0.075 m, so the depth step is
//    Z^2 (1/8) / (f b).
//
// Geometry: the depth image is registered to the colour camera (optical frame C,
// z forward, x right, y down); the IR camera is taken to sit at C's origin and the
// IR projector `baseline_m` beside it along C's x axis. We put the projector on
// the right (+x) by default, as on the real Kinect seen from behind (looking out
// through the sensor, the projector is right of the IR camera): shadows then fall
// to the left of foreground objects in the image.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>

#include "common/error.h"
#include "common/random.h"
#include "frame/camera.h"
#include "frame/frame.h"
#include "sim/render/kinect_renderer.h"

namespace singulate::sim {

struct KinectNoiseConfig {
  /// false: depth is the ideal depth rounded to millimetres (range limits still
  /// apply), colour is unchanged, and no random numbers are drawn.
  bool enabled = true;

  // Axial noise (Nguyen et al. 2012), Gaussian along the optical axis:
  // sigma_z = axial_base_m + axial_quadratic_per_m (z - axial_offset_m)^2
  //           + axial_angle_m_sqrt_m / sqrt(z) * theta^2 / (pi/2 - theta)^2.
  // sigma_z is the total spread of measured depth: the Gaussian added before
  // quantisation has the variance sigma_z^2 - step^2 / 12 (the fit is of real,
  // quantised data). theta comes from the ideal depth's local surface normal.
  double axial_base_m = 0.0012;          ///< metres
  double axial_quadratic_per_m = 0.0019; ///< metres per square metre
  double axial_offset_m = 0.4;           ///< metres
  double axial_angle_m_sqrt_m = 0.0001;  ///< angle term coefficient, m^1.5; 0 disables it
  double max_incidence_angle_rad = 1.4;  ///< theta is clamped here (80 deg) where the fit blows up

  /// Lateral noise (Nguyen et al. 2012: 0.8 px frontal): each pixel reads the
  /// depth of a neighbour displaced by (round(N(0, s)), round(N(0, s))) pixels.
  /// 0 disables it.
  double lateral_stddev_px = 0.8;

  // Disparity quantisation (Khoshelham & Elberink 2012), at the camera's fx.
  double baseline_m = 0.075;        ///< IR projector to IR camera, metres
  double disparity_step_px = 0.125; ///< disparity quantum, pixels; 0 disables quantisation

  /// Pixels the IR projector cannot light (seen by z-buffering each depth pixel
  /// in the projector's view) have no reading.
  bool projector_shadow = true;
  std::string projector_side = "right";  ///< "right" (+x of C) or "left" (-x)

  /// A depth discontinuity between 4-neighbours is a jump larger than this
  /// fraction of the nearer depth (or a neighbour without depth).
  double edge_jump_ratio = 0.02;
  /// Probability that a pixel beside a discontinuity has no reading. With the
  /// lateral jitter this makes edges ragged over 1-2 px. 0 disables it.
  double edge_dropout_probability = 0.5;

  /// Gaussian noise on each colour channel, in 8-bit levels; 0 disables it.
  double rgb_noise_stddev = 2.0;

  /// Threads for the per-pixel work; 0 = one per core. The frame does not
  /// depend on it.
  int threads = 0;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("enabled", enabled);
    f("axial_base_m", axial_base_m);
    f("axial_quadratic_per_m", axial_quadratic_per_m);
    f("axial_offset_m", axial_offset_m);
    f("axial_angle_m_sqrt_m", axial_angle_m_sqrt_m);
    f("max_incidence_angle_rad", max_incidence_angle_rad);
    f("lateral_stddev_px", lateral_stddev_px);
    f("baseline_m", baseline_m);
    f("disparity_step_px", disparity_step_px);
    f("projector_shadow", projector_shadow);
    f("projector_side", projector_side);
    f("edge_jump_ratio", edge_jump_ratio);
    f("edge_dropout_probability", edge_dropout_probability);
    f("rgb_noise_stddev", rgb_noise_stddev);
    f("threads", threads);
  }
  /// Appends a problem for each invalid field (named `path`.field).
  void validate(Problems* problems, const std::string& file, const std::string& path) const;

  /// +1 when the projector is at +x of the camera frame, -1 at -x.
  double projectorSign() const { return projector_side == "left" ? -1.0 : 1.0; }
};

/// The published axial standard deviation (metres) at depth z_m for a surface
/// whose normal makes angle theta_rad with the ray (clamped to max_incidence_angle_rad).
/// Includes the disparity quantisation's share: it is the total spread of measured depth.
double kinectAxialStddev(const KinectNoiseConfig& config, double z_m, double theta_rad = 0.0);

/// Depth step (metres) between adjacent disparity levels at depth z_m: z^2 step / (fx b).
double kinectDepthStep(const KinectNoiseConfig& config, double fx, double z_m);

/// The depth (metres) the Kinect reports for true depth z_m with quantisation only:
/// fx b / d_q with d = fx b / z rounded to the disparity step. 0 when d_q is 0.
double quantiseKinectDepth(const KinectNoiseConfig& config, double fx, double z_m);

/// (height x width) CV_8UC1: 255 where the projector cannot light the surface seen
/// in depth_m (CV_32FC1, metres, 0 = nothing), else 0. Ignores config.enabled and
/// config.projector_shadow; uses baseline_m, projector_side and the intrinsics' fx.
cv::Mat projectorShadowMask(const cv::Mat& depth_m, const CameraIntrinsics& intrinsics,
                            const KinectNoiseConfig& config);

/// (height x width) CV_8UC1: 255 at pixels with depth beside a depth
/// discontinuity (edge_jump_ratio), else 0.
cv::Mat depthDiscontinuityMask(const cv::Mat& depth_m, const KinectNoiseConfig& config);

/// Applies the noise model to the ideal images and quantises to a Frame: depth in
/// millimetres (depth_scale 0.001), 0 outside [min_range, max_range]; labels are
/// the ideal ground truth, copied. All randomness comes from `rng`: one 64-bit
/// draw seeds (deriveSeed) a stream per block of 16 image rows, each drawn in
/// row-major pixel order, so equal inputs and seed give identical frames on any
/// number of threads. With noise disabled `rng` is not touched.
/// Throws InputError when the images do not match the intrinsics or the config
/// or intrinsics are invalid.
Frame makeKinectFrame(const KinectRenderer::Images& images, const CameraIntrinsics& intrinsics,
                      const Eigen::Isometry3d& X_BC, const KinectNoiseConfig& config, RandomGenerator& rng);

}  // namespace singulate::sim
