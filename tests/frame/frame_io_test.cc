#include "frame/frame_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "common/random.h"

namespace singulate {
namespace {
namespace fs = std::filesystem;

Frame makeFrame(std::uint64_t seed) {
  Frame f;
  f.intrinsics.width = 64;
  f.intrinsics.height = 48;
  f.intrinsics.cx = 31.5;
  f.intrinsics.cy = 23.5;
  RandomGenerator rng(seed);
  f.rgb = cv::Mat(48, 64, CV_8UC3);
  f.depth = cv::Mat(48, 64, CV_16UC1);
  f.labels = cv::Mat(48, 64, CV_16UC1);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) {
      f.rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(rng.uniformInt(0, 255), rng.uniformInt(0, 255), rng.uniformInt(0, 255));
      f.depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(rng.uniformInt(0, 4000));
      f.labels.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(rng.uniformInt(0, 12));
    }
  f.X_BC.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  f.X_BC.translation() = Eigen::Vector3d(0.1, -0.2, 1.35);
  return f;
}

class FrameIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("singulate_frame_io_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FrameIoTest, RoundTripGivesTheSameArrays) {
  const Frame f = makeFrame(1);
  writeFrame(f, dir_);
  const Frame g = readFrame(dir_);
  EXPECT_EQ(cv::norm(f.rgb, g.rgb, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(f.depth, g.depth, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(f.labels, g.labels, cv::NORM_INF), 0);
  EXPECT_EQ(g.intrinsics.width, 64);
  EXPECT_EQ(g.intrinsics.cx, 31.5);
  EXPECT_EQ(g.depth_scale, 0.001);
  // Shortest round-trip formatting: the pose comes back exactly.
  EXPECT_EQ((f.X_BC.matrix() - g.X_BC.matrix()).cwiseAbs().maxCoeff(), 0.0);
}

TEST_F(FrameIoTest, WritingTwiceGivesIdenticalBytes) {
  writeFrame(makeFrame(2), dir_ / "a");
  writeFrame(makeFrame(2), dir_ / "b");
  for (const char* name : {"rgb.png", "depth.png", "labels.png", "camera.yaml"}) {
    std::ifstream a(dir_ / "a" / name, std::ios::binary), b(dir_ / "b" / name, std::ios::binary);
    const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_FALSE(sa.empty());
    EXPECT_EQ(sa, sb) << name;
  }
}

TEST_F(FrameIoTest, LabelsAreOptional) {
  Frame f = makeFrame(3);
  f.labels.release();
  writeFrame(f, dir_);
  EXPECT_FALSE(readFrame(dir_).hasLabels());
}

TEST_F(FrameIoTest, MissingFilesAreNamed) {
  writeFrame(makeFrame(4), dir_);
  fs::remove(dir_ / "depth.png");
  try {
    readFrame(dir_);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("depth.png"), std::string::npos);
  }
  EXPECT_THROW(readFrame(dir_ / "nope"), InputError);
}

TEST_F(FrameIoTest, MismatchedSizeIsRejected) {
  writeFrame(makeFrame(5), dir_);
  cv::imwrite((dir_ / "rgb.png").string(), cv::Mat(10, 10, CV_8UC3, cv::Scalar(1, 2, 3)));
  try {
    readFrame(dir_);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("10x10"), std::string::npos);
  }
}

TEST_F(FrameIoTest, CorruptImageAndWrongDepthFormatAreRejected) {
  writeFrame(makeFrame(6), dir_);
  { std::ofstream(dir_ / "rgb.png") << "not a png"; }
  EXPECT_THROW(readFrame(dir_), InputError);
  writeFrame(makeFrame(6), dir_);
  cv::imwrite((dir_ / "depth.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(5)));
  try {
    readFrame(dir_);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pixel format"), std::string::npos);
  }
}

TEST_F(FrameIoTest, BadCameraYamlNamesTheField) {
  writeFrame(makeFrame(7), dir_);
  { std::ofstream(dir_ / "camera.yaml") << "width: 64\nheight: 48\nfx: -3\n"; }
  try {
    readFrame(dir_);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos);
  }
}

TEST_F(FrameIoTest, OutputFolderIsNotOverwrittenWithoutForce) {
  fs::create_directories(dir_);
  { std::ofstream(dir_ / "keep.txt") << "mine"; }
  EXPECT_THROW(prepareOutputDir(dir_, false), InputError);
  EXPECT_NO_THROW(prepareOutputDir(dir_, true));
  EXPECT_TRUE(fs::exists(dir_ / "keep.txt"));
  EXPECT_NO_THROW(prepareOutputDir(dir_ / "new", false));
  EXPECT_TRUE(fs::is_directory(dir_ / "new"));
}

}  // namespace
}  // namespace singulate
