#pragma once
// The simulated head Kinect's renderer: draws the scene from the camera's optical
// frame C into offscreen images (RGB, metric depth, ground-truth item labels) on
// an OSMesa OpenGL context. Ideal and noise-free; kinect_noise.h turns the images
// into a Kinect-like Frame.
//
// Usage: upload each mesh once (addMesh), create drawables from meshes
// (addInstance), and per frame set only their poses and render:
//
//   KinectRenderer renderer(intrinsics);
//   const int box = renderer.addMesh(makeBoxMesh({0.1, 0.1, 0.1}));
//   const int item = renderer.addInstance(box, /*label=*/3);
//   renderer.setPose(item, X_BM);
//   KinectRenderer::Images images = renderer.render(X_BC);
//
// Frames: poses are of mesh frame M (or camera optical frame C: z forward, x
// right, y down) in the robot base frame B. Pixel (u, v) has its centre on the
// ray ((u - cx) / fx, (v - cy) / fy, 1) in C, exactly.
//
// Not thread-safe; owns one GL context, made current on each call.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "common/error.h"
#include "frame/camera.h"
#include "sim/geometry/mesh.h"

namespace singulate::sim {

/// Shading and clipping of the renderer. Defaults suit a lab scene lit from above.
struct KinectRendererConfig {
  Eigen::Vector3d light_direction_B{0.3, 0.2, 1.0};  ///< towards the light, base frame; normalised on use
  double ambient = 0.35;                              ///< ambient light factor, [0, 1]
  double diffuse = 0.65;                              ///< Lambert light factor, [0, 1]
  Eigen::Vector3d background_rgb{0.0, 0.0, 0.0};      ///< colour where nothing is drawn, RGB in [0, 1]
  double near_clip_m = 0.05;   ///< nearest drawn depth; geometry nearer is clipped
  double far_clip_m = 20.0;    ///< farthest drawn depth
  bool cull_back_faces = true; ///< skip faces seen from behind (meshes are closed, CCW outside)
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("light_direction_B", light_direction_B);
    f("ambient", ambient);
    f("diffuse", diffuse);
    f("background_rgb", background_rgb);
    f("near_clip_m", near_clip_m);
    f("far_clip_m", far_clip_m);
    f("cull_back_faces", cull_back_faces);
  }
  /// Appends a problem for each invalid field (named `path`.field).
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

/// What the last render() cost, for benchmarks.
struct RenderStats {
  double draw_s = 0.0;      ///< clear + draw calls until the GPU (llvmpipe) finished
  double readback_s = 0.0;  ///< glReadPixels of the three images
  int instances_drawn = 0;
  std::size_t triangles_drawn = 0;
};

class KinectRenderer {
 public:
  /// Ideal images of one render, (height x width) each, row 0 at the top.
  struct Images {
    cv::Mat rgb;      ///< CV_8UC3, BGR, shaded colour; background_rgb where nothing is drawn
    cv::Mat depth_m;  ///< CV_32FC1, metres along the optical z axis; 0 where nothing is drawn
    cv::Mat labels;   ///< CV_16UC1, the drawn instance's label; 0 = background, table or robot
  };

  /// Validates the intrinsics and config (InputError naming the bad field, with
  /// file "<renderer>") and creates the GL context and framebuffers (RenderError
  /// when the graphics stack cannot).
  explicit KinectRenderer(const CameraIntrinsics& intrinsics, const KinectRendererConfig& config = {});
  ~KinectRenderer();
  KinectRenderer(const KinectRenderer&) = delete;
  KinectRenderer& operator=(const KinectRenderer&) = delete;

  /// Uploads a mesh (vertices, indices and texture) once; returns its id.
  /// Throws InputError for an inconsistent mesh (sizes, indices out of range,
  /// non-finite values, a texture without texture coordinates).
  int addMesh(const TriMesh& mesh);
  /// A drawable of an uploaded mesh with the given label (0 for the table, the
  /// robot and anything else that is not an item); visible, at the identity pose.
  /// Throws InputError for an unknown mesh id.
  int addInstance(int mesh_id, std::uint16_t label);
  /// Sets the pose X_BM of an instance's mesh frame M in base frame B. Throws
  /// InputError for an unknown instance id or a non-finite pose.
  void setPose(int instance_id, const Eigen::Isometry3d& X_BM);
  /// Hides or shows an instance. Throws InputError for an unknown instance id.
  void setVisible(int instance_id, bool visible);

  /// Renders the scene seen from the camera at X_BC (optical frame C in base
  /// frame B). Throws InputError for a non-finite pose.
  Images render(const Eigen::Isometry3d& X_BC);

  const CameraIntrinsics& intrinsics() const;
  const KinectRendererConfig& config() const;
  int meshCount() const;
  int instanceCount() const;
  const RenderStats& lastRenderStats() const;
  /// GL_VERSION of the context, e.g. "4.5 (Core Profile) Mesa 22.3.6".
  const std::string& glVersion() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The OpenGL projection matrix (column-vector convention, maps optical-frame
/// points to clip space) for which pixel (u, v)'s centre lies exactly on the ray
/// ((u - cx) / fx, (v - cy) / fy, 1). Image row v is drawn to GL window row v,
/// so read-back rows come out top-first without a flip (which mirrors triangle
/// winding: front faces are clockwise in window coordinates).
Eigen::Matrix4d kinectProjection(const CameraIntrinsics& intrinsics, double near_m, double far_m);

}  // namespace singulate::sim
