// Benchmarks of the OSMesa Kinect: one frame of a 12-item pile with a
// PR2-sized robot in view, against the floor of a bare OSMesa clear + depth
// read-back; the noise model; and the organised cloud.
#include <benchmark/benchmark.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "common/random.h"
#include "frame/point_cloud.h"
#include "sim/render/kinect_noise.h"
#include "sim/render/kinect_renderer.h"

namespace singulate::sim {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double roll = 0, double pitch = 0, double yaw = 0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d y = -(up - up.dot(z) * z).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << y.cross(z), y, z;
  X.translation() = eye;
  return X;
}

cv::Mat checkerTexture(int size, int seed) {
  cv::Mat t(size, size, CV_8UC3);
  for (int v = 0; v < size; ++v) {
    for (int u = 0; u < size; ++u) {
      const bool on = ((u / 16) + (v / 16) + seed) % 2 == 0;
      t.at<cv::Vec3b>(v, u) = on ? cv::Vec3b(40, 180, 220) : cv::Vec3b(200, 60, 30);
    }
  }
  return t;
}

// The benchmark scene: a table, 12 items of 500-2000 triangles (half textured)
// in a pile, and 60 primitive robot links (24-segment cylinders, boxes, spheres),
// the right arm reaching into the pile in front of the head Kinect.
struct Scene {
  CameraIntrinsics k;
  std::unique_ptr<KinectRenderer> renderer;
  std::vector<int> items;
  std::vector<Eigen::Isometry3d> item_poses;
  Eigen::Isometry3d X_BC;
  std::size_t triangles = 0;

  Scene() {
    renderer = std::make_unique<KinectRenderer>(k);
    X_BC = lookAt({0.05, 0.0, 1.45}, {0.65, 0.0, 0.72});
    auto add = [&](const TriMesh& m, std::uint16_t label, const Eigen::Isometry3d& X_BM) {
      const int id = renderer->addInstance(renderer->addMesh(m), label);
      renderer->setPose(id, X_BM);
      triangles += m.triangleCount();
      return id;
    };
    TriMesh table = makeBoxMesh({1.0, 1.4, 0.05});
    table.colour = {0.55f, 0.45f, 0.35f};
    add(table, 0, pose(0.8, 0, 0.70));
    for (int i = 0; i < 12; ++i) {
      // 500-2000 triangles each: spheres, flattened ellipsoids and finely cut cylinders.
      TriMesh m = (i % 3 == 0)   ? makeSphereMesh(0.035 + 0.003 * i, 12 + i)
                  : (i % 3 == 1) ? makeCylinderMesh(0.03 + 0.002 * i, 0.08, 125 + 35 * i)
                                 : makeSphereMesh(0.04, 12 + i);
      if (i % 3 == 2) {
        for (Eigen::Vector3f& p : m.positions) p = p.cwiseProduct(Eigen::Vector3f(1.4f, 0.9f, 0.6f));
      }
      m.colour = {0.2f + 0.05f * i, 0.8f - 0.05f * i, 0.5f};
      if (i % 2 == 0) m.texture = checkerTexture(128, i);
      const double x = 0.58 + 0.06 * (i % 4), y = -0.1 + 0.07 * (i / 4);
      const Eigen::Isometry3d X = pose(x, y, 0.77 + 0.02 * (i % 2), 0.3 * i, 0.2 * i, 0.5 * i);
      items.push_back(add(m, static_cast<std::uint16_t>(i + 1), X));
      item_poses.push_back(X);
    }
    // Robot: base, torso, head, two 7-link arms with grippers, and small parts.
    int links = 0;
    auto link = [&](const TriMesh& m, const Eigen::Isometry3d& X) {
      TriMesh c = m;
      c.colour = {0.75f, 0.75f, 0.78f};
      add(c, 0, X);
      ++links;
    };
    link(makeBoxMesh({0.65, 0.65, 0.25}), pose(-0.1, 0, 0.15));
    link(makeBoxMesh({0.3, 0.4, 0.9}), pose(-0.15, 0, 0.8));
    link(makeBoxMesh({0.15, 0.3, 0.12}), pose(0.0, 0, 1.5));
    for (int side : {-1, 1}) {
      const double y0 = 0.19 * side;
      // The right arm (side -1) reaches into the pile; the left is tucked.
      const double reach = side < 0 ? 1.0 : 0.3;
      for (int j = 0; j < 7; ++j) {
        const double t = j / 6.0;
        const Eigen::Isometry3d X = pose(0.05 + reach * 0.55 * t, y0 + (side < 0 ? 0.17 * t : 0.0),
                                         1.1 - reach * 0.28 * t, 0, M_PI / 2 - 0.4 * reach, 0);
        link(makeCylinderMesh(0.06 - 0.004 * j, 0.16), X);
        link(makeSphereMesh(0.055 - 0.004 * j, 8), X * pose(0, 0, 0.08));
        link(makeBoxMesh({0.05, 0.05, 0.05}), X * pose(0, 0.05, 0));
      }
      const Eigen::Isometry3d grip = pose(0.05 + reach * 0.6, y0 + (side < 0 ? 0.17 : 0.0), 1.1 - reach * 0.3);
      link(makeBoxMesh({0.08, 0.02, 0.04}), grip * pose(0, 0.02, -0.02));
      link(makeBoxMesh({0.08, 0.02, 0.04}), grip * pose(0, -0.02, -0.02));
    }
    while (links < 60) link(makeCylinderMesh(0.02, 0.1), pose(-0.3, 0.3 - 0.03 * links, 0.3 + 0.01 * links));
  }

  // A simulation step moves the items a little; only poses change.
  void step(int n) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      renderer->setPose(items[i], item_poses[i] * pose(0.0005 * (n % 10), 0, 0, 0, 0, 0.01 * (n % 7)));
    }
  }
};

// The fastest repetition, next to the median: the machine is shared, and the
// minimum is the best estimate of the unloaded cost.
double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

Scene& scene() {
  static Scene s;
  return s;
}

void BM_FloorOsMesaClearAndDepthReadback(benchmark::State& state) {
  // The floor: a bare 640x480 OSMesa buffer, cleared, its depth read back as floats.
  const int w = 640, h = 480;
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  std::vector<unsigned char> buffer(static_cast<std::size_t>(w) * h * 4);
  std::vector<float> depth(static_cast<std::size_t>(w) * h);
  OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h);
  glEnable(GL_DEPTH_TEST);
  for (auto _ : state) {
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
    benchmark::DoNotOptimize(depth.data());
  }
  OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  OSMesaDestroyContext(ctx);
}
BENCHMARK(BM_FloorOsMesaClearAndDepthReadback)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minimum);

void BM_RenderIdealImages(benchmark::State& state) {
  Scene& s = scene();
  int n = 0;
  double draw = 0, readback = 0;
  for (auto _ : state) {
    s.step(n++);
    KinectRenderer::Images im = s.renderer->render(s.X_BC);
    benchmark::DoNotOptimize(im.depth_m.data);
    draw += s.renderer->lastRenderStats().draw_s;
    readback += s.renderer->lastRenderStats().readback_s;
  }
  state.counters["draw_ms"] = 1000 * draw / n;
  state.counters["readback_ms"] = 1000 * readback / n;
  state.counters["triangles"] = static_cast<double>(s.triangles);
  state.counters["instances"] = s.renderer->instanceCount();
}
BENCHMARK(BM_RenderIdealImages)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minimum);

void BM_RenderLookingAway(benchmark::State& state) {
  // Breakdown: all 73 draw calls and their vertices, but every triangle clipped:
  // the per-draw and vertex cost without fragments.
  Scene& s = scene();
  const Eigen::Isometry3d X_BC = lookAt({0.05, 0.0, 1.45}, {-1.0, 0.0, 1.45});
  for (auto _ : state) {
    KinectRenderer::Images im = s.renderer->render(X_BC);
    benchmark::DoNotOptimize(im.depth_m.data);
  }
}
BENCHMARK(BM_RenderLookingAway)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minimum);

void BM_RenderSubset(benchmark::State& state) {
  // Breakdown: the renderer's own clear + read-back (no instances), then the table
  // alone (a full screen of fragments), then table + items without the robot.
  Scene& s = scene();
  const int n_items = static_cast<int>(s.items.size());
  const int mode = static_cast<int>(state.range(0));
  state.SetLabel(mode == 0 ? "nothing" : mode == 1 ? "table" : "table+items");
  for (int i = 0; i < s.renderer->instanceCount(); ++i) {
    const bool table = i == 0, item = i >= 1 && i <= n_items;
    s.renderer->setVisible(i, (mode >= 1 && table) || (mode >= 2 && item));
  }
  for (auto _ : state) {
    KinectRenderer::Images im = s.renderer->render(s.X_BC);
    benchmark::DoNotOptimize(im.depth_m.data);
  }
  for (int i = 0; i < s.renderer->instanceCount(); ++i) s.renderer->setVisible(i, true);
}
BENCHMARK(BM_RenderSubset)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minimum);

void BM_KinectNoise(benchmark::State& state) {
  Scene& s = scene();
  const KinectRenderer::Images im = s.renderer->render(s.X_BC);
  // 0: noise off (millimetre conversion only); 1: full model; 2: full model on one thread.
  KinectNoiseConfig c;
  c.enabled = state.range(0) != 0;
  if (state.range(0) == 2) c.threads = 1;
  state.SetLabel(state.range(0) == 0 ? "off" : state.range(0) == 1 ? "on" : "on, 1 thread");
  RandomGenerator rng(1);
  for (auto _ : state) {
    Frame f = makeKinectFrame(im, s.k, s.X_BC, c, rng);
    benchmark::DoNotOptimize(f.depth.data);
  }
}
BENCHMARK(BM_KinectNoise)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minimum);

void BM_KinectNoiseWithout(benchmark::State& state) {
  // Where the noise model's time goes: the full model with one effect switched off.
  Scene& s = scene();
  const KinectRenderer::Images im = s.renderer->render(s.X_BC);
  KinectNoiseConfig c;
  switch (state.range(0)) {
    case 0: state.SetLabel("lateral"); c.lateral_stddev_px = 0; break;
    case 1: state.SetLabel("axial"); c.axial_base_m = c.axial_quadratic_per_m = c.axial_angle_m_sqrt_m = 0; break;
    case 2: state.SetLabel("angle term"); c.axial_angle_m_sqrt_m = 0; break;
    case 3: state.SetLabel("quantisation"); c.disparity_step_px = 0; break;
    case 4: state.SetLabel("shadow"); c.projector_shadow = false; break;
    case 5: state.SetLabel("edge dropout"); c.edge_dropout_probability = 0; break;
    case 6: state.SetLabel("rgb"); c.rgb_noise_stddev = 0; break;
    default: break;
  }
  RandomGenerator rng(1);
  for (auto _ : state) {
    Frame f = makeKinectFrame(im, s.k, s.X_BC, c, rng);
    benchmark::DoNotOptimize(f.depth.data);
  }
}
BENCHMARK(BM_KinectNoiseWithout)->DenseRange(0, 6)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minimum);

void BM_KinectFrame(benchmark::State& state) {
  // The headline measure: one RGB + depth + labels frame, rendered and with Kinect noise.
  Scene& s = scene();
  RandomGenerator rng(2);
  const KinectNoiseConfig c;
  int n = 0;
  for (auto _ : state) {
    s.step(n++);
    Frame f = makeKinectFrame(s.renderer->render(s.X_BC), s.k, s.X_BC, c, rng);
    benchmark::DoNotOptimize(f.depth.data);
  }
}
BENCHMARK(BM_KinectFrame)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minimum);

void BM_OrganizedCloud(benchmark::State& state) {
  Scene& s = scene();
  RandomGenerator rng(3);
  const Frame f = makeKinectFrame(s.renderer->render(s.X_BC), s.k, s.X_BC, KinectNoiseConfig{}, rng);
  for (auto _ : state) {
    CloudXYZRGB::Ptr cloud = organizedCloud(f);
    benchmark::DoNotOptimize(cloud->points.data());
  }
}
BENCHMARK(BM_OrganizedCloud)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minimum);

}  // namespace
}  // namespace singulate::sim

BENCHMARK_MAIN();
