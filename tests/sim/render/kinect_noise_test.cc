// Tests of sim/render/kinect_noise: the seeded Kinect noise model.
#include "sim/render/kinect_noise.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "common/config_fields.h"
#include "common/yaml_fields.h"
#include "frame/frame_io.h"
#include "sim/render/render_test_scene.h"

namespace singulate::sim {
namespace {

using test::addBoxOnTable;
using test::addTable;
using test::constantImages;
using test::lookingDown;
using test::lookingOblique;
using test::translation;

// A config with every effect off except those a test switches back on.
KinectNoiseConfig allOff() {
  KinectNoiseConfig c;
  c.axial_base_m = 0.0;
  c.axial_quadratic_per_m = 0.0;
  c.axial_angle_m_sqrt_m = 0.0;
  c.lateral_stddev_px = 0.0;
  c.disparity_step_px = 0.0;
  c.projector_shadow = false;
  c.edge_dropout_probability = 0.0;
  c.rgb_noise_stddev = 0.0;
  return c;
}

// A wall facing the camera at depth z (camera frame = base frame), filling the view.
KinectRenderer::Images renderWall(const CameraIntrinsics& k, double z) {
  KinectRenderer r(k);
  const int wall = r.addInstance(r.addMesh(makeBoxMesh({6.0, 6.0, 0.02})), 0);
  r.setPose(wall, translation(0, 0, z + 0.01));
  return r.render(Eigen::Isometry3d::Identity());
}

// Depth statistics (metres) over the central 400 x 300 pixels, valid readings only.
struct Stats {
  double mean = 0, stddev = 0;
  int valid = 0;
};
Stats centralStats(const Frame& f) {
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int v = 90; v < 390; ++v) {
    for (int u = 120; u < 520; ++u) {
      const double z = f.depthAt(u, v);
      if (z == 0) continue;
      sum += z;
      sum2 += z * z;
      ++n;
    }
  }
  Stats s;
  s.valid = n;
  s.mean = sum / n;
  s.stddev = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
  return s;
}

std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::filesystem::path tempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("singulate_render_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(KinectNoiseConfig, DefaultsValidate) {
  Problems p;
  KinectNoiseConfig{}.validate(&p, "f", "noise");
  EXPECT_TRUE(p.empty());
}

TEST(KinectNoiseConfig, LoadsYamlAndNamesBadFields) {
  const YAML::Node node = parseYaml(R"yaml(
enabled: true
lateral_stddev_px: 0.5
projector_side: left
edge_dropout_probability: 1.5
bogus: 3
)yaml",
                                    "noise.yaml");
  Problems p;
  YamlFields fields(node, "noise.yaml", "noise", &p);
  KinectNoiseConfig c;
  readConfig(fields, &c);
  fields.finish();
  EXPECT_EQ(c.lateral_stddev_px, 0.5);
  EXPECT_EQ(c.projectorSign(), -1.0);
  c.validate(&p, "noise.yaml", "noise");
  std::set<std::string> fields_named;
  for (const Problem& problem : p.list()) fields_named.insert(problem.field);
  EXPECT_EQ(fields_named, (std::set<std::string>{"noise.bogus", "noise.edge_dropout_probability"}));

  KinectNoiseConfig bad;
  bad.projector_side = "up";
  bad.baseline_m = 0;
  Problems q;
  bad.validate(&q, "f", "noise");
  EXPECT_EQ(q.list().size(), 2u);
}

TEST(KinectNoise, PublishedFiguresAreReproduced) {
  KinectNoiseConfig c;
  // Nguyen et al. 2012: about 1.9 mm at 1 m and 6.1 mm at 2 m for frontal surfaces.
  EXPECT_NEAR(kinectAxialStddev(c, 1.0), 0.0019, 0.00005);
  EXPECT_NEAR(kinectAxialStddev(c, 2.0), 0.0061, 0.00005);
  // The angle term: theta = 60 deg adds 0.0001 / sqrt(z) * 4.
  EXPECT_NEAR(kinectAxialStddev(c, 1.0, M_PI / 3) - kinectAxialStddev(c, 1.0), 0.0004, 1e-9);
  // Khoshelham & Elberink 2012 at f = 580 px: 2.9 mm at 1 m, 11.5 mm at 2 m, 26 mm at 3 m.
  EXPECT_NEAR(kinectDepthStep(c, 580, 1.0), 0.0029, 0.0001);
  EXPECT_NEAR(kinectDepthStep(c, 580, 2.0), 0.0115, 0.0001);
  EXPECT_NEAR(kinectDepthStep(c, 580, 3.0), 0.026, 0.0005);
  // Quantised depths are fx b / (n / 8).
  const double q = quantiseKinectDepth(c, 525, 1.9);
  const double n = 525 * 0.075 / q / 0.125;
  EXPECT_NEAR(n, std::round(n), 1e-9);
  EXPECT_NEAR(q, 1.9, kinectDepthStep(c, 525, 1.9) / 2 + 1e-9);
}

TEST(KinectNoise, DisabledGivesIdealMillimetresAndDrawsNothing) {
  const CameraIntrinsics k;
  KinectRenderer r(k);
  addTable(&r);
  addBoxOnTable(&r, {0.1, 0.1, 0.1}, 0.0, 0.0, 0.0, 3);
  const KinectRenderer::Images im = r.render(lookingOblique());
  KinectNoiseConfig c;
  c.enabled = false;
  RandomGenerator rng(7);
  const Frame f = makeKinectFrame(im, k, lookingOblique(), c, rng);
  EXPECT_EQ(rng.bits(), RandomGenerator(7).bits());
  EXPECT_EQ(cv::norm(f.rgb, im.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(f.labels, im.labels, cv::NORM_INF), 0.0);
  EXPECT_TRUE(f.X_BC.isApprox(lookingOblique()));
  EXPECT_EQ(f.depth_scale, 0.001);
  for (int v = 0; v < k.height; v += 7) {
    for (int u = 0; u < k.width; u += 7) {
      const float z = im.depth_m.at<float>(v, u);
      const int expected = (z >= k.min_range && z <= k.max_range) ? static_cast<int>(std::lround(z * 1000.0)) : 0;
      EXPECT_EQ(f.depth.at<std::uint16_t>(v, u), expected);
    }
  }
}

TEST(KinectNoise, FlatWallSpreadMatchesModelAt1And2m) {
  // Full default model on a frontal wall; measured spread within 25% of the
  // published sigma_z. Observed: within about 5%.
  const CameraIntrinsics k;
  const KinectNoiseConfig c;
  for (double z : {1.0, 2.0}) {
    RandomGenerator rng(deriveSeed(11, static_cast<std::uint64_t>(z * 10)));
    const Frame f = makeKinectFrame(renderWall(k, z), k, Eigen::Isometry3d::Identity(), c, rng);
    const Stats s = centralStats(f);
    const double model = kinectAxialStddev(c, z);
    EXPECT_EQ(s.valid, 400 * 300) << "a frontal wall has no holes";
    EXPECT_NEAR(s.stddev, model, 0.25 * model) << "z = " << z << " m";
    EXPECT_NEAR(s.mean, z, 0.002) << "z = " << z << " m";
    std::cout << "wall at " << z << " m: stddev " << s.stddev * 1000 << " mm, model " << model * 1000 << " mm\n";
  }
}

TEST(KinectNoise, AxialNoiseIsGaussian) {
  // Axial noise alone on a wall at 2 m (sigma 6.1 mm, well above the 1 mm
  // rounding): the spread and the share beyond 2 and 3 sigma of a Gaussian
  // (about 4% and 0.2% after rounding). 120,000 samples: binomial errors about
  // 0.06% and 0.014%.
  const CameraIntrinsics k;
  KinectNoiseConfig c = allOff();
  c.axial_base_m = KinectNoiseConfig{}.axial_base_m;
  c.axial_quadratic_per_m = KinectNoiseConfig{}.axial_quadratic_per_m;
  RandomGenerator rng(8);
  const Frame f = makeKinectFrame(renderWall(k, 2.0), k, Eigen::Isometry3d::Identity(), c, rng);
  const double sigma = kinectAxialStddev(c, 2.0);
  int beyond2 = 0, beyond3 = 0, n = 0;
  for (int v = 90; v < 390; ++v) {
    for (int u = 120; u < 520; ++u) {
      const double e = std::abs(f.depthAt(u, v) - 2.0) / sigma;
      beyond2 += e > 2.0;
      beyond3 += e > 3.0;
      ++n;
    }
  }
  EXPECT_NEAR(centralStats(f).stddev, std::sqrt(sigma * sigma + 1e-6 / 12), 0.02 * sigma);
  // Depth is in whole millimetres: |error| > 2 sigma (12.1 mm) means >= 13 mm, i.e. > 12.5 mm before rounding.
  auto tailShare = [&](double limit_m) {
    const double t = (std::floor(limit_m * 1000) + 0.5) / 1000 / sigma;
    return std::erfc(t / std::sqrt(2.0));
  };
  EXPECT_NEAR(static_cast<double>(beyond2) / n, tailShare(2 * sigma), 0.004);
  EXPECT_NEAR(static_cast<double>(beyond3) / n, tailShare(3 * sigma), 0.0008);
}

TEST(KinectNoise, ASteepWallTakesTheAngleTerm) {
  // A wall turned 60 degrees about the camera's y axis: at 1 m the angle term adds
  // 0.0001 * 4 = 0.4 mm to the frontal 1.9 mm. The spread of (reading - ideal depth) over
  // pixels between 0.8 and 1.4 m matches the model at each pixel's own incidence, and is
  // well above the spread the model gives without the angle term.
  const CameraIntrinsics k;
  KinectRenderer r(k);
  const int wall = r.addInstance(r.addMesh(makeBoxMesh({6.0, 6.0, 0.02})), 0);
  Eigen::Isometry3d X_CW = translation(0, 0, 1.0);
  X_CW.linear() = Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  r.setPose(wall, X_CW);
  const KinectRenderer::Images images = r.render(Eigen::Isometry3d::Identity());
  const Eigen::Vector3d n_C = X_CW.linear() * Eigen::Vector3d::UnitZ();

  KinectNoiseConfig c = allOff();
  c.axial_base_m = KinectNoiseConfig{}.axial_base_m;
  c.axial_quadratic_per_m = KinectNoiseConfig{}.axial_quadratic_per_m;
  c.axial_angle_m_sqrt_m = KinectNoiseConfig{}.axial_angle_m_sqrt_m;
  RandomGenerator rng(21);
  const Frame f = makeKinectFrame(images, k, Eigen::Isometry3d::Identity(), c, rng);
  double residual2 = 0, model2 = 0, frontal2 = 0;
  int n = 0;
  for (int v = 2; v < k.height - 2; ++v) {
    for (int u = 2; u < k.width - 2; ++u) {
      const double z = images.depth_m.at<float>(v, u);
      if (z < 0.8 || z > 1.4 || f.depthAt(u, v) == 0) continue;
      const Eigen::Vector3d ray = Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).normalized();
      const double theta = std::acos(std::abs(ray.dot(n_C)));
      const double e = f.depthAt(u, v) - z;
      residual2 += e * e;
      model2 += std::pow(kinectAxialStddev(c, z, theta), 2) + 1e-6 / 12;  // plus the millimetre rounding
      frontal2 += std::pow(kinectAxialStddev(c, z), 2) + 1e-6 / 12;
      ++n;
    }
  }
  ASSERT_GT(n, 50000);
  const double measured = std::sqrt(residual2 / n), model = std::sqrt(model2 / n), frontal = std::sqrt(frontal2 / n);
  EXPECT_NEAR(measured, model, 0.03 * model);
  EXPECT_GT(measured, frontal * 1.1);
  std::cout << "wall at 60 deg: spread " << measured * 1000 << " mm, model " << model * 1000 << " mm, frontal model "
            << frontal * 1000 << " mm over " << n << " pixels\n";
}

TEST(KinectNoise, DepthTakesDisparityQuantisationLevels) {
  const CameraIntrinsics k;
  const double fb = k.fx * 0.075;
  // Quantisation only: every pixel of a wall at 1.9 m reads the same level.
  KinectNoiseConfig only_q = allOff();
  only_q.disparity_step_px = 0.125;
  RandomGenerator rng(3);
  const Frame flat = makeKinectFrame(renderWall(k, 1.9), k, Eigen::Isometry3d::Identity(), only_q, rng);
  const int level_mm = static_cast<int>(std::lround(quantiseKinectDepth(only_q, k.fx, 1.9) * 1000));
  EXPECT_NE(level_mm, 1900);
  EXPECT_EQ(cv::countNonZero(flat.depth != level_mm), 0);

  // Full noise at 2 m: readings spread over several levels and nothing between.
  const KinectNoiseConfig c;
  const Frame noisy = makeKinectFrame(renderWall(k, 2.0), k, Eigen::Isometry3d::Identity(), c, rng);
  std::set<int> values;
  for (int v = 90; v < 390; ++v) {
    for (int u = 120; u < 520; ++u) values.insert(noisy.depth.at<std::uint16_t>(v, u));
  }
  EXPECT_GE(values.size(), 3u);
  EXPECT_LE(values.size(), 12u);
  for (int mm : values) {
    const double n = fb / (mm / 1000.0) / 0.125;  // disparity in steps: near an integer
    const double level = fb / (std::round(n) * 0.125);
    EXPECT_NEAR(mm / 1000.0, level, 0.0005 + 1e-9) << mm;
  }

  // A slanted surface (the table, obliquely) shows depth in steps of z^2 / (8 fx b).
  KinectRenderer r(k);
  addTable(&r);
  const Frame slanted = makeKinectFrame(r.render(lookingOblique()), k, lookingOblique(), only_q, rng);
  std::set<int> column;
  for (int v = 0; v < k.height; ++v) {
    const int mm = slanted.depth.at<std::uint16_t>(v, 320);
    if (mm > 0) column.insert(mm);
  }
  ASSERT_GT(column.size(), 10u);
  for (auto it = std::next(column.begin()); it != column.end(); ++it) {
    const double z = *it / 1000.0;
    const double gap = (*it - *std::prev(it)) / 1000.0;
    EXPECT_NEAR(gap, kinectDepthStep(only_q, k.fx, z), 0.001 + 0.1 * kinectDepthStep(only_q, k.fx, z)) << *it;
  }
}

TEST(KinectNoise, ProjectorShadowFallsBesideItemsAwayFromProjector) {
  // A 0.2 m tall box under the looking-down camera: its top is at 0.8 m, the table
  // at 1 m. A projector b to the right shadows fx b (1/0.8 - 1/1) = 9.8 px of table
  // left of the box (columns 277..286 in the continuous model), none on the right.
  const CameraIntrinsics k;
  KinectRenderer r(k);
  addTable(&r);
  addBoxOnTable(&r, {0.1, 0.1, 0.2}, 0.0, 0.0, 0.0, 1);
  const KinectRenderer::Images im = r.render(lookingDown());
  const int row = 240;
  ASSERT_EQ(im.labels.at<std::uint16_t>(row, 287), 1);  // first box column: 319.5 - 525 * 0.05 / 0.8 = 286.7
  ASSERT_EQ(im.labels.at<std::uint16_t>(row, 286), 0);
  ASSERT_EQ(im.labels.at<std::uint16_t>(row, 352), 1);  // last box column: 352.3
  KinectNoiseConfig only_shadow = allOff();
  only_shadow.projector_shadow = true;
  for (const std::string side : {"right", "left"}) {
    only_shadow.projector_side = side;
    RandomGenerator rng(5);
    const Frame f = makeKinectFrame(im, k, lookingDown(), only_shadow, rng);
    auto depth = [&](int u) { return f.depth.at<std::uint16_t>(row, u); };
    // Shadowed columns (one pixel of slack at the band's far end) and lit ones.
    const int band_start = side == "right" ? 278 : 353, band_end = side == "right" ? 286 : 361;
    for (int u = band_start; u <= band_end; ++u) EXPECT_EQ(depth(u), 0) << side << " u = " << u;
    for (int u = 287; u <= 352; ++u) EXPECT_EQ(depth(u), 800) << side << " u = " << u;
    const int lit_start = side == "right" ? 353 : 200, lit_end = side == "right" ? 440 : 276;
    for (int u = lit_start; u <= lit_end; ++u) EXPECT_EQ(depth(u), 1000) << side << " u = " << u;
    EXPECT_EQ(cv::countNonZero(projectorShadowMask(im.depth_m, k, only_shadow).row(row)), 9) << side;
  }

  // With the full model the band's core is still missing.
  RandomGenerator rng(6);
  const Frame f = makeKinectFrame(im, k, lookingDown(), KinectNoiseConfig{}, rng);
  int missing = 0, total = 0;
  for (int v = 215; v <= 265; ++v) {
    for (int u = 280; u <= 284; ++u) {
      missing += f.depth.at<std::uint16_t>(v, u) == 0;
      ++total;
    }
  }
  EXPECT_GT(missing, 0.9 * total);
}

TEST(KinectNoise, EdgeDropoutRemovesPixelsAtDepthDiscontinuities) {
  const CameraIntrinsics k;
  KinectRenderer r(k);
  addTable(&r);
  addBoxOnTable(&r, {0.15, 0.1, 0.1}, 0.05, 0.0, 0.5, 1);
  const KinectRenderer::Images im = r.render(lookingOblique());
  KinectNoiseConfig c = allOff();
  const cv::Mat edges = depthDiscontinuityMask(im.depth_m, c);
  const int edge_pixels = cv::countNonZero(edges);
  ASSERT_GT(edge_pixels, 200);
  for (double p : {1.0, 0.5}) {
    c.edge_dropout_probability = p;
    RandomGenerator rng(9);
    const Frame f = makeKinectFrame(im, k, lookingOblique(), c, rng);
    const cv::Mat missing = (f.depth == 0) & (im.depth_m > 0);
    EXPECT_EQ(cv::countNonZero(missing & ~edges), 0) << "only edge pixels drop";
    // Fraction dropped: binomial, about 0.02 standard deviation here.
    EXPECT_NEAR(static_cast<double>(cv::countNonZero(missing & edges)) / edge_pixels, p, 0.08) << p;
  }
}

TEST(KinectNoise, LateralJitterMovesEdgesByAPixelOrTwo) {
  // A vertical depth step at u = 320. A pixel left of it reads the far side when
  // its displacement round(N(0, 0.8)) >= its distance to the step.
  const CameraIntrinsics k;
  KinectRenderer::Images im = constantImages(k, 1.0f);
  im.depth_m.colRange(320, k.width).setTo(1.5f);
  KinectNoiseConfig c = allOff();
  c.lateral_stddev_px = 0.8;
  RandomGenerator rng(21);
  const Frame f = makeKinectFrame(im, k, Eigen::Isometry3d::Identity(), c, rng);
  auto farFraction = [&](int u) {
    return static_cast<double>(cv::countNonZero(f.depth.col(u) == 1500)) / k.height;
  };
  auto phi = [](double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); };
  EXPECT_NEAR(farFraction(319), 1 - phi(0.5 / 0.8), 0.06);  // 0.27
  EXPECT_NEAR(farFraction(318), 1 - phi(1.5 / 0.8), 0.03);  // 0.03
  EXPECT_EQ(farFraction(314), 0.0);
  EXPECT_NEAR(farFraction(320), phi(0.5 / 0.8), 0.06);      // 0.73
}

TEST(KinectNoise, OutOfRangeDepthIsMissing) {
  const CameraIntrinsics k;
  for (bool enabled : {true, false}) {
    KinectNoiseConfig c;
    c.enabled = enabled;
    RandomGenerator rng(1);
    EXPECT_EQ(cv::countNonZero(makeKinectFrame(constantImages(k, 0.45f), k, {}, c, rng).depth), 0);
    EXPECT_EQ(cv::countNonZero(makeKinectFrame(constantImages(k, 4.3f), k, {}, c, rng).depth), 0);
    EXPECT_EQ(cv::countNonZero(makeKinectFrame(constantImages(k, 0.0f), k, {}, c, rng).depth), 0);
  }
}

TEST(KinectNoise, ColourNoiseIsMild) {
  const CameraIntrinsics k;
  KinectNoiseConfig c = allOff();
  c.rgb_noise_stddev = 2.0;
  RandomGenerator rng(4);
  const Frame f = makeKinectFrame(constantImages(k, 1.0f, 128), k, {}, c, rng);
  cv::Mat diff;
  f.rgb.convertTo(diff, CV_64FC3, 1.0, -128.0);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  // round(N(0, 2)) has standard deviation sqrt(4 + 1/12) = 2.02.
  EXPECT_NEAR(stddev[0], std::sqrt(4.0 + 1.0 / 12), 0.05);
  EXPECT_NEAR(mean[0], 0.0, 0.02);
}

TEST(KinectNoise, SameSeedGivesByteIdenticalFrameFiles) {
  const CameraIntrinsics k;
  auto frameFiles = [&](std::uint64_t seed, const std::string& name) {
    KinectRenderer r(k);  // a fresh renderer and context per run
    addTable(&r);
    addBoxOnTable(&r, {0.1, 0.07, 0.05}, 0.05, 0.02, 0.4, 1);
    addBoxOnTable(&r, {0.05, 0.05, 0.12}, -0.1, -0.05, 1.1, 2);
    RandomGenerator rng(seed);
    const Frame f = makeKinectFrame(r.render(lookingOblique()), k, lookingOblique(), KinectNoiseConfig{}, rng);
    const auto dir = tempDir(name);
    writeFrame(f, dir);
    std::map<std::string, std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      files[entry.path().filename().string()] = readBytes(entry.path());
    }
    std::filesystem::remove_all(dir);
    return files;
  };
  const auto a = frameFiles(42, "a"), b = frameFiles(42, "b"), c = frameFiles(43, "c");
  ASSERT_GE(a.size(), 3u);
  EXPECT_TRUE(a == b);
  EXPECT_NE(a.at("depth.png"), c.at("depth.png"));
}

TEST(KinectNoise, FrameDoesNotDependOnThreadCount) {
  const CameraIntrinsics k;
  KinectRenderer r(k);
  addTable(&r);
  addBoxOnTable(&r, {0.1, 0.07, 0.05}, 0.05, 0.02, 0.4, 1);
  const KinectRenderer::Images im = r.render(lookingOblique());
  std::vector<Frame> frames;
  for (int threads : {1, 2, 3, 7}) {
    KinectNoiseConfig c;
    c.threads = threads;
    RandomGenerator rng(77);
    frames.push_back(makeKinectFrame(im, k, lookingOblique(), c, rng));
  }
  for (const Frame& f : frames) {
    EXPECT_EQ(cv::norm(f.depth, frames[0].depth, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(f.rgb, frames[0].rgb, cv::NORM_INF), 0.0);
  }
}

TEST(KinectNoise, RejectsImagesThatDoNotMatchTheIntrinsics) {
  CameraIntrinsics k;
  KinectRenderer::Images im = constantImages(k, 1.0f);
  k.width = 320;
  RandomGenerator rng(1);
  EXPECT_THROW(makeKinectFrame(im, k, {}, KinectNoiseConfig{}, rng), InputError);
  KinectNoiseConfig bad;
  bad.rgb_noise_stddev = -1;
  EXPECT_THROW(makeKinectFrame(constantImages(CameraIntrinsics{}, 1.0f), CameraIntrinsics{}, {}, bad, rng), InputError);
}

}  // namespace
}  // namespace singulate::sim
