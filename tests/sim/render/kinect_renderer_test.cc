// Tests of sim/render/kinect_renderer: the noise-free OSMesa Kinect.
#include "sim/render/kinect_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <set>

#include "common/config_fields.h"
#include "common/yaml_fields.h"
#include "frame/point_cloud.h"
#include "sim/render/kinect_noise.h"
#include "sim/render/render_test_scene.h"

namespace singulate::sim {
namespace {

using test::addBoxOnTable;
using test::addTable;
using test::kCameraHeight;
using test::kTableTopZ;
using test::lookingDown;
using test::lookingOblique;
using test::planeDepth;
using test::translation;

std::set<std::uint16_t> labelSet(const cv::Mat& labels) {
  std::set<std::uint16_t> out;
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) out.insert(labels.at<std::uint16_t>(v, u));
  }
  return out;
}

Frame idealFrame(const KinectRenderer::Images& im, const CameraIntrinsics& k, const Eigen::Isometry3d& X_BC) {
  KinectNoiseConfig off;
  off.enabled = false;
  RandomGenerator rng(1);
  return makeKinectFrame(im, k, X_BC, off, rng);
}

void expectConstructionFails(const CameraIntrinsics& k, const std::string& field) {
  try {
    KinectRenderer r(k);
    FAIL() << "expected InputError naming " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(KinectRenderer, RejectsBadCameraParameters) {
  CameraIntrinsics k;
  k.width = 0;
  expectConstructionFails(k, "camera.width");
  k = {};
  k.height = -480;
  expectConstructionFails(k, "camera.height");
  k = {};
  k.fx = 0;
  expectConstructionFails(k, "camera.fx");
  k = {};
  k.fy = -525;
  expectConstructionFails(k, "camera.fy");
  k = {};
  k.min_range = 4.0;
  k.max_range = 4.0;
  expectConstructionFails(k, "camera.max_range");
  k = {};
  k.min_range = 5.0;
  expectConstructionFails(k, "camera.max_range");
}

TEST(KinectRenderer, RejectsBadConfigMeshesAndIds) {
  KinectRendererConfig config;
  config.far_clip_m = 0.01;
  EXPECT_THROW(KinectRenderer(CameraIntrinsics{}, config), InputError);
  EXPECT_TRUE([] {
    Problems p;
    KinectRendererConfig{}.validate(&p, "f", "renderer");
    return p.empty();
  }());

  KinectRenderer r(CameraIntrinsics{});
  TriMesh bad = makeBoxMesh({0.1, 0.1, 0.1});
  bad.indices.push_back(1000);
  bad.indices.push_back(0);
  bad.indices.push_back(1);
  EXPECT_THROW(r.addMesh(bad), InputError);
  TriMesh no_uvs = makeBoxMesh({0.1, 0.1, 0.1});
  no_uvs.uvs.clear();
  no_uvs.texture = cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_THROW(r.addMesh(no_uvs), InputError);
  EXPECT_THROW(r.addInstance(0, 1), InputError);  // no mesh yet
  const int mesh = r.addMesh(makeBoxMesh({0.1, 0.1, 0.1}));
  const int inst = r.addInstance(mesh, 1);
  EXPECT_THROW(r.setPose(inst + 1, Eigen::Isometry3d::Identity()), InputError);
  EXPECT_THROW(r.setVisible(-1, true), InputError);
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = std::nan("");
  EXPECT_THROW(r.setPose(inst, nan_pose), InputError);
  EXPECT_THROW(r.render(nan_pose), InputError);
  EXPECT_EQ(r.meshCount(), 1);
  EXPECT_EQ(r.instanceCount(), 1);
}

TEST(KinectRendererConfig, LoadsYamlAndRejectsUnknownKeys) {
  const YAML::Node node = parseYaml("ambient: 0.5\nlight_direction_B: [0, 0, 1]\nshininess: 3\n", "render.yaml");
  Problems p;
  YamlFields fields(node, "render.yaml", "renderer", &p);
  KinectRendererConfig c;
  readConfig(fields, &c);
  fields.finish();
  EXPECT_EQ(c.ambient, 0.5);
  EXPECT_EQ(c.light_direction_B, Eigen::Vector3d(0, 0, 1));
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "renderer.shininess");
  KinectRendererConfig bad;
  bad.light_direction_B.setZero();
  bad.diffuse = 2;
  Problems q;
  bad.validate(&q, "render.yaml", "renderer");
  EXPECT_EQ(q.list().size(), 2u);
}

TEST(KinectRenderer, ProjectionMapsPixelCentresToPinholeRays) {
  const CameraIntrinsics k;
  const Eigen::Matrix4d P = kinectProjection(k, 0.05, 20.0);
  for (const Eigen::Vector3d& p_C : {Eigen::Vector3d(0.1, -0.2, 1.3), Eigen::Vector3d(-0.4, 0.3, 2.0)}) {
    const Eigen::Vector4d clip = P * p_C.homogeneous();
    const double window_x = (clip.x() / clip.w() + 1.0) * k.width / 2.0;
    const double window_y = (clip.y() / clip.w() + 1.0) * k.height / 2.0;
    // Pixel u's centre is at window x = u + 0.5 (image row v at window row v).
    EXPECT_NEAR(window_x - 0.5, k.fx * p_C.x() / p_C.z() + k.cx, 1e-9);
    EXPECT_NEAR(window_y - 0.5, k.fy * p_C.y() / p_C.z() + k.cy, 1e-9);
    EXPECT_GT(clip.z() / clip.w(), -1.0);
    EXPECT_LT(clip.z() / clip.w(), 1.0);
  }
}

TEST(KinectRenderer, DrawsPointsOnThePixelThePinholeModelGives) {
  // Camera frame = base frame. Small cubes at assorted points each label the
  // pixel their centre projects to.
  const CameraIntrinsics k;
  KinectRenderer r(k);
  const int cube = r.addMesh(makeBoxMesh({0.006, 0.006, 0.006}));
  const std::vector<Eigen::Vector3d> points = {{0.0, 0.0, 1.0},    {0.31, -0.2, 1.2}, {-0.5, 0.35, 1.5},
                                               {0.2, 0.25, 0.8},   {-0.9, -0.6, 2.5}, {0.05, -0.02, 0.6}};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int inst = r.addInstance(cube, static_cast<std::uint16_t>(i + 1));
    r.setPose(inst, translation(points[i].x(), points[i].y(), points[i].z()));
  }
  const KinectRenderer::Images im = r.render(Eigen::Isometry3d::Identity());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    const int u = static_cast<int>(std::lround(k.fx * p.x() / p.z() + k.cx));
    const int v = static_cast<int>(std::lround(k.fy * p.y() / p.z() + k.cy));
    EXPECT_EQ(im.labels.at<std::uint16_t>(v, u), i + 1) << "point " << i << " at pixel " << u << ", " << v;
    // The pixel's ray meets the cube's near face or, off-axis, a side face.
    EXPECT_GE(im.depth_m.at<float>(v, u), p.z() - 0.003 - 1e-5);
    EXPECT_LE(im.depth_m.at<float>(v, u), p.z() + 0.003);
  }
}

TEST(KinectRenderer, PixelCoverageFollowsPixelCentres) {
  // A frontal slab whose left and top edges sit at fractional pixel positions:
  // a pixel is covered exactly when its centre (u, v) is inside. An error of half
  // a pixel in the convention flips one of the two cases.
  const CameraIntrinsics k;
  const double z = 1.0;
  for (double edge : {99.3, 99.7}) {
    KinectRenderer r(k);
    const int slab = r.addInstance(r.addMesh(makeBoxMesh({1.0, 1.0, 0.01})), 7);
    // Edge at pixel coordinate `edge` in both u and v, slab extending right and down.
    const double x_edge = (edge - k.cx) / k.fx * z, y_edge = (edge - k.cy) / k.fy * z;
    r.setPose(slab, translation(x_edge + 0.5, y_edge + 0.5, z + 0.005));
    const KinectRenderer::Images im = r.render(Eigen::Isometry3d::Identity());
    const int first = static_cast<int>(std::ceil(edge));  // 100
    EXPECT_EQ(im.labels.at<std::uint16_t>(300, first), 7) << "edge " << edge;
    EXPECT_EQ(im.labels.at<std::uint16_t>(300, first - 1), 0) << "edge " << edge;
    EXPECT_EQ(im.labels.at<std::uint16_t>(first, 300), 7) << "edge " << edge;
    EXPECT_EQ(im.labels.at<std::uint16_t>(first - 1, 300), 0) << "edge " << edge;
  }
}

TEST(KinectRenderer, TableDepthMatchesGeometryWithin1mm) {
  // Observed residual is float rounding (< 0.01 mm); the required tolerance is 1 mm.
  const CameraIntrinsics k;
  for (const Eigen::Isometry3d& X_BC : {lookingDown(), lookingOblique()}) {
    KinectRenderer r(k);
    addTable(&r);
    const KinectRenderer::Images im = r.render(X_BC);
    int checked = 0;
    double worst = 0.0;
    for (int v = 0; v < k.height; v += 3) {
      for (int u = 0; u < k.width; u += 3) {
        const double expected = planeDepth(k, X_BC, u, v, kTableTopZ);
        const double z = im.depth_m.at<float>(v, u);
        if (z == 0.0) continue;  // beyond the table's edge (oblique view)
        worst = std::max(worst, std::abs(z - expected));
        ++checked;
      }
    }
    EXPECT_GT(checked, 10000);
    EXPECT_LT(worst, 0.001);
  }
}

TEST(KinectRenderer, BackProjectedTablePointsLieOnTablePlaneWithin2mm) {
  // Through the millimetre frame and the organised cloud; residual is the 0.5 mm
  // depth rounding at most.
  const CameraIntrinsics k;
  KinectRenderer r(k);
  addTable(&r);
  const Eigen::Isometry3d X_BC = lookingOblique();
  const Frame frame = idealFrame(r.render(X_BC), k, X_BC);
  const CloudXYZRGB::Ptr cloud = organizedCloud(frame);
  int valid = 0;
  double worst = 0.0;
  for (const pcl::PointXYZRGB& p : cloud->points) {
    if (!std::isfinite(p.z)) continue;
    ++valid;
    worst = std::max(worst, std::abs(p.z - kTableTopZ));
  }
  EXPECT_GT(valid, 100000);
  EXPECT_LT(worst, 0.002);
}

TEST(KinectRenderer, ItemDepthAndPositionMatchPoseWithin2mm) {
  const CameraIntrinsics k;
  KinectRenderer r(k);
  addTable(&r);
  const Eigen::Vector3d size(0.12, 0.08, 0.06);
  const double x = 0.06, y = -0.09;
  addBoxOnTable(&r, size, x, y, 0.3, 5);
  const Eigen::Isometry3d X_BC = lookingDown();
  const Frame frame = idealFrame(r.render(X_BC), k, X_BC);
  const double top_depth = kCameraHeight - (kTableTopZ + size.z());  // 0.94 m
  const Eigen::Isometry3d X_BM = translation(x, y, kTableTopZ + size.z() / 2, 0.3);
  // Pixels whose ray meets the top face (1 mm inside its edges) show the item at
  // the top's depth; the centroid of the item's top-depth points is the pose.
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0, top_pixels = 0;
  double worst_depth = 0.0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double z = frame.depthAt(u, v);
      const Eigen::Vector3d p_M = X_BM.inverse() * (X_BC * backProject(k, u, v, top_depth));
      if (std::abs(p_M.x()) < size.x() / 2 - 0.001 && std::abs(p_M.y()) < size.y() / 2 - 0.001) {
        EXPECT_EQ(frame.labels.at<std::uint16_t>(v, u), 5) << u << ", " << v;
        worst_depth = std::max(worst_depth, std::abs(z - top_depth));
        ++top_pixels;
      }
      if (frame.labels.at<std::uint16_t>(v, u) != 5 || z > top_depth + 0.0005) continue;  // side faces are deeper
      sum += (X_BC * backProject(k, u, v, z)).head<2>();
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  EXPECT_LT(worst_depth, 0.002);
  const Eigen::Vector2d centroid = sum / n;
  EXPECT_NEAR(centroid.x(), x, 0.002);
  EXPECT_NEAR(centroid.y(), y, 0.002);
  // The top face's area matches too: 0.12 x 0.08 m at 0.94 m is about 10,600 px.
  const double expected_pixels = size.x() * size.y() * k.fx * k.fy / (top_depth * top_depth);
  EXPECT_NEAR(n, expected_pixels, 0.02 * expected_pixels);
  EXPECT_GT(top_pixels, 0.95 * expected_pixels);
}

TEST(KinectRenderer, LabelsHoldExactlyTheVisibleItemsNearerThanTheTable) {
  const CameraIntrinsics k;
  KinectRenderer r(k);
  addTable(&r);
  addBoxOnTable(&r, {0.1, 0.1, 0.1}, -0.2, 0.1, 0.0, 1);   // visible
  addBoxOnTable(&r, {0.05, 0.05, 0.05}, 0.2, 0.0, 0.0, 2); // hidden under the slab below
  const int roof = addBoxOnTable(&r, {0.2, 0.2, 0.02}, 0.2, 0.0, 0.0, 3);
  r.setPose(roof, translation(0.2, 0.0, kTableTopZ + 0.15));  // a slab held above item 2
  addBoxOnTable(&r, {0.1, 0.1, 0.1}, 1.2, 0.0, 0.0, 4);    // outside the field of view
  const int hidden = addBoxOnTable(&r, {0.1, 0.1, 0.1}, 0.0, -0.25, 0.0, 5);
  r.setVisible(hidden, false);

  const Eigen::Isometry3d X_BC = lookingDown();
  const KinectRenderer::Images im = r.render(X_BC);
  EXPECT_EQ(labelSet(im.labels), (std::set<std::uint16_t>{0, 1, 3}));

  // Item pixels are nearer than the table behind them; label-0 pixels are table.
  int item_pixels = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double z = im.depth_m.at<float>(v, u);
      const double table = planeDepth(k, X_BC, u, v, kTableTopZ);
      if (im.labels.at<std::uint16_t>(v, u) != 0) {
        EXPECT_LT(z, table) << u << ", " << v;
        ++item_pixels;
      } else {
        EXPECT_NEAR(z, table, 0.001) << u << ", " << v;
      }
    }
  }
  EXPECT_GT(item_pixels, 10000);

  // Showing item 5 again brings its label back.
  r.setVisible(hidden, true);
  EXPECT_EQ(labelSet(r.render(X_BC).labels), (std::set<std::uint16_t>{0, 1, 3, 5}));
}

TEST(KinectRenderer, RobotLinksOccludeItems) {
  // A link (label 0) between camera and item hides the item where it passes.
  const CameraIntrinsics k;
  KinectRenderer r(k);
  addTable(&r);
  addBoxOnTable(&r, {0.2, 0.2, 0.05}, 0.0, 0.0, 0.0, 9);
  const int link = r.addInstance(r.addMesh(makeCylinderMesh(0.03, 0.6)), 0);
  Eigen::Isometry3d X_BL = translation(0.0, 0.0, 1.2);
  X_BL.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // axis along x_B
  r.setPose(link, X_BL);
  const KinectRenderer::Images im = r.render(lookingDown());
  const int cu = static_cast<int>(k.cx + 0.5), cv = static_cast<int>(k.cy + 0.5);
  EXPECT_EQ(im.labels.at<std::uint16_t>(cv, cu), 0);
  EXPECT_NEAR(im.depth_m.at<float>(cv, cu), kCameraHeight - 1.2 - 0.03, 1e-3);
  EXPECT_EQ(im.labels.at<std::uint16_t>(cv + 40, cu), 9);  // beside the link, the item shows
}

TEST(KinectRenderer, ShowsColoursTexturesAndLambertShading) {
  const CameraIntrinsics k;
  KinectRendererConfig config;
  KinectRenderer r(k, config);
  addTable(&r);
  addBoxOnTable(&r, {0.1, 0.1, 0.05}, -0.2, 0.0, 0.0, 1, {0.8f, 0.1f, 0.1f});
  // A textured box: top half of the image green, bottom half blue (BGR).
  TriMesh textured = makeBoxMesh({0.16, 0.16, 0.05});
  textured.colour = {1, 1, 1};
  textured.texture = cv::Mat(64, 64, CV_8UC3, cv::Scalar(255, 0, 0));
  textured.texture.rowRange(0, 32).setTo(cv::Scalar(0, 255, 0));
  const int tex = r.addInstance(r.addMesh(textured), 2);
  r.setPose(tex, translation(0.2, 0.0, kTableTopZ + 0.025));
  const Eigen::Isometry3d X_BC = lookingDown();
  const KinectRenderer::Images im = r.render(X_BC);

  auto pixelOf = [&](double x, double y, double z) {
    const Eigen::Vector3d p_C = X_BC.inverse() * Eigen::Vector3d(x, y, z);
    return cv::Point(static_cast<int>(std::lround(k.fx * p_C.x() / p_C.z() + k.cx)),
                     static_cast<int>(std::lround(k.fy * p_C.y() / p_C.z() + k.cy)));
  };
  // Red box top: albedo * (ambient + diffuse * n.l), n = +z, light (0.3, 0.2, 1) normalised.
  const double shade = config.ambient + config.diffuse * (1.0 / Eigen::Vector3d(0.3, 0.2, 1.0).norm());
  const cv::Vec3b red = im.rgb.at<cv::Vec3b>(pixelOf(-0.2, 0.0, kTableTopZ + 0.05));
  EXPECT_NEAR(red[2], 0.8 * shade * 255, 2.0);
  EXPECT_NEAR(red[1], 0.1 * shade * 255, 2.0);
  EXPECT_NEAR(red[0], 0.1 * shade * 255, 2.0);
  // Texture v = 1 (image top) is at the box's +y side, which is up in this view.
  const cv::Vec3b upper = im.rgb.at<cv::Vec3b>(pixelOf(0.2, 0.04, kTableTopZ + 0.05));
  const cv::Vec3b lower = im.rgb.at<cv::Vec3b>(pixelOf(0.2, -0.04, kTableTopZ + 0.05));
  EXPECT_NEAR(upper[1], 255 * shade, 2.0);
  EXPECT_LT(upper[0], 5);
  EXPECT_NEAR(lower[0], 255 * shade, 2.0);
  EXPECT_LT(lower[1], 5);
  // Background where nothing is drawn: the oblique view sees past the table.
  KinectRenderer empty(k);
  const KinectRenderer::Images none = empty.render(X_BC);
  EXPECT_EQ(cv::countNonZero(none.depth_m), 0);
  EXPECT_EQ(cv::countNonZero(none.labels), 0);
  EXPECT_EQ(cv::norm(none.rgb, cv::NORM_INF), 0.0);
}

TEST(KinectRenderer, PoseUpdatesMoveItemsWithoutReupload) {
  const CameraIntrinsics k;
  KinectRenderer r(k);
  addTable(&r);
  const int item = addBoxOnTable(&r, {0.1, 0.1, 0.1}, 0.0, 0.0, 0.0, 4);
  const Eigen::Isometry3d X_BC = lookingDown();
  auto centroidU = [&] {
    const KinectRenderer::Images im = r.render(X_BC);
    // Top-face pixels only: side faces come into view as the box moves.
    const cv::Mat top = (im.labels == 4) & (im.depth_m < 0.905f);
    const cv::Moments m = cv::moments(top, true);
    return m.m10 / m.m00;
  };
  const double u0 = centroidU();
  r.setPose(item, translation(0.1, 0.0, kTableTopZ + 0.05));
  const double u1 = centroidU();
  // 0.1 m at the top face's 0.9 m depth is 58 px.
  EXPECT_NEAR(u1 - u0, 0.1 * k.fx / 0.9, 1.0);
  EXPECT_EQ(r.meshCount(), 2);
}

TEST(KinectRenderer, RendersIdenticalBytesFromSeparateContexts) {
  // Two renderers (two OSMesa contexts, llvmpipe threads) used in turn.
  const CameraIntrinsics k;
  auto scene = [](KinectRenderer* r) {
    addTable(r);
    addBoxOnTable(r, {0.1, 0.07, 0.05}, 0.05, 0.02, 0.4, 1);
    addBoxOnTable(r, {0.05, 0.05, 0.12}, -0.1, -0.05, 1.1, 2);
  };
  KinectRenderer a(k), b(k);
  scene(&a);
  scene(&b);
  const KinectRenderer::Images ia = a.render(lookingOblique());
  const KinectRenderer::Images ib = b.render(lookingOblique());
  const KinectRenderer::Images ia2 = a.render(lookingOblique());
  for (const auto* other : {&ib, &ia2}) {
    EXPECT_EQ(cv::norm(ia.rgb, other->rgb, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(ia.labels, other->labels, cv::NORM_INF), 0.0);
    EXPECT_EQ(std::memcmp(ia.depth_m.data, other->depth_m.data, ia.depth_m.total() * sizeof(float)), 0);
  }
  EXPECT_NE(a.glVersion().find("Core"), std::string::npos) << a.glVersion();
}

}  // namespace
}  // namespace singulate::sim
