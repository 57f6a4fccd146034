#include "frame/frame_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/config_fields.h"
#include "common/file_io.h"
#include "common/yaml_fields.h"

namespace singulate {
namespace fs = std::filesystem;
namespace {

// The width and height a PNG file's header states, read before decoding so that a header
// claiming a huge image is refused without allocating it.
std::pair<int, int> pngSize(const fs::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() != static_cast<std::streamsize>(sizeof header) || !std::equal(kSignature, kSignature + 8, header) ||
      !std::equal(header + 12, header + 16, "IHDR")) {
    throw InputError(path.string(), "", fmt::format("{} image is not a PNG file", what));
  }
  auto be32 = [&](int at) {
    return (std::uint32_t{header[at]} << 24) | (std::uint32_t{header[at + 1]} << 16) |
           (std::uint32_t{header[at + 2]} << 8) | std::uint32_t{header[at + 3]};
  };
  const std::uint32_t w = be32(16), h = be32(20);
  if (w > 1u << 20 || h > 1u << 20) {
    throw InputError(path.string(), "", fmt::format("{} image header claims {}x{} pixels", what, w, h));
  }
  return {static_cast<int>(w), static_cast<int>(h)};
}

cv::Mat readImage(const fs::path& path, int expected_type, const char* what, const CameraIntrinsics& k) {
  requireInputFile(path, fmt::format("{} image", what));
  const auto [w, h] = pngSize(path, what);
  if (w != k.width || h != k.height) {
    throw InputError(path.string(), "",
                     fmt::format("image is {}x{} but camera.yaml says {}x{}", w, h, k.width, k.height));
  }
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path.string(), "", fmt::format("cannot decode {} image: {}", what, e.err));
  }
  if (image.empty()) throw InputError(path.string(), "", fmt::format("corrupt or unreadable {} image", what));
  if (image.type() != expected_type) {
    throw InputError(path.string(), "",
                     fmt::format("{} image has the wrong pixel format (OpenCV type {}, expected {})", what,
                                 image.type(), expected_type));
  }
  return image;
}

void readPose(YamlFields y, Eigen::Isometry3d* X) {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  y.read("xyz", &xyz);
  if (xyz.cwiseAbs().maxCoeff() > 10) {
    y.problems()->add(y.file(), y.fieldPath("xyz"), "must be within 10 m of the robot base on every axis");
  }
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (y.has("rotation")) {
    const YAML::Node rows = y.raw("rotation");
    bool ok = rows.IsSequence() && rows.size() == 3;
    for (std::size_t r = 0; ok && r < 3; ++r) {
      ok = rows[r].IsSequence() && rows[r].size() == 3;
      for (std::size_t c = 0; ok && c < 3; ++c) ok = YAML::convert<double>::decode(rows[r][c], R(r, c));
    }
    if (!ok) {
      y.problems()->add(y.file(), y.fieldPath("rotation"), "expected a 3x3 list of numbers");
    } else if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
               R.determinant() < 0) {
      y.problems()->add(y.file(), y.fieldPath("rotation"), "is not a rotation matrix");
    }
  } else if (y.has("quaternion_wxyz")) {
    Eigen::Vector4d q(1, 0, 0, 0);
    y.read("quaternion_wxyz", &q);
    if (q.norm() < 1e-9) {
      y.problems()->add(y.file(), y.fieldPath("quaternion_wxyz"), "has zero length");
    } else {
      R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    }
  }
  y.finish();
  X->linear() = R;
  X->translation() = xyz;
}

}  // namespace

Frame readFrame(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(dir.string(), "",
                     ec ? "frame folder cannot be read: " + ec.message() : "frame folder does not exist");
  }
  Frame frame;

  // camera.yaml first: the images are checked against it. Every key is required: a frame
  // read with default intrinsics or an identity pose would be processed in the wrong frame.
  const fs::path camera_path = dir / "camera.yaml";
  if (!fs::exists(fs::symlink_status(camera_path, ec)))
    throw InputError(camera_path.string(), "", "missing camera.yaml");
  const YAML::Node root = loadYamlFile(camera_path.string());
  Problems problems;
  if (!root.IsMap()) throw InputError(camera_path.string(), "", "is empty or not a map of keys");
  for (const char* key : {"width", "height", "fx", "fy", "cx", "cy", "min_range", "max_range", "depth_scale", "X_BC"}) {
    problems.check(root[key] && !root[key].IsNull(), camera_path.string(), key,
                   "missing (every camera.yaml key is required)");
  }
  if (root["X_BC"] && root["X_BC"].IsMap()) {
    const YAML::Node pose = root["X_BC"];
    problems.check(pose["xyz"] && !pose["xyz"].IsNull(), camera_path.string(), "X_BC.xyz", "missing");
    problems.check((pose["rotation"] && !pose["rotation"].IsNull()) ||
                       (pose["quaternion_wxyz"] && !pose["quaternion_wxyz"].IsNull()),
                   camera_path.string(), "X_BC", "needs a rotation (3x3 list) or a quaternion_wxyz");
  }
  YamlFields y(root, camera_path.string(), "", &problems);
  readConfig(y, &frame.intrinsics);
  y.read("depth_scale", &frame.depth_scale);
  readPose(y.child("X_BC"), &frame.X_BC);
  y.finish();
  frame.intrinsics.validate(&problems, camera_path.string(), "");
  problems.check(frame.depth_scale > 0 && frame.depth_scale <= 1, camera_path.string(), "depth_scale",
                 fmt::format("must be in (0, 1] m per unit, got {}", frame.depth_scale));
  problems.throwIfAny();

  frame.rgb = readImage(dir / "rgb.png", CV_8UC3, "colour", frame.intrinsics);
  frame.depth = readImage(dir / "depth.png", CV_16UC1, "16-bit depth", frame.intrinsics);
  if (fs::exists(fs::symlink_status(dir / "labels.png", ec))) {
    frame.labels = readImage(dir / "labels.png", CV_16UC1, "16-bit label", frame.intrinsics);
  }
  return frame;
}

void writeFrame(const Frame& frame, const fs::path& dir) {
  fs::create_directories(dir);
  const std::vector<int> png_flags = {cv::IMWRITE_PNG_COMPRESSION, 3};
  auto write = [&](const char* name, const cv::Mat& image) {
    if (!cv::imwrite((dir / name).string(), image, png_flags)) {
      throw InputError((dir / name).string(), "", "cannot write image");
    }
  };
  write("rgb.png", frame.rgb);
  write("depth.png", frame.depth);
  if (frame.hasLabels()) write("labels.png", frame.labels);

  // Shortest round-trip number formatting keeps the file exact and readable.
  const CameraIntrinsics& k = frame.intrinsics;
  const Eigen::Matrix3d R = frame.X_BC.linear();
  const Eigen::Vector3d t = frame.X_BC.translation();
  std::string text = fmt::format(
      "# Camera intrinsics (pixels), range (metres), depth.png units (metres per unit),\n"
      "# and X_BC: the optical frame (z forward, x right, y down) in the robot base frame.\n"
      "width: {}\nheight: {}\nfx: {}\nfy: {}\ncx: {}\ncy: {}\nmin_range: {}\nmax_range: {}\ndepth_scale: {}\n"
      "X_BC:\n  xyz: [{}, {}, {}]\n  rotation:\n    - [{}, {}, {}]\n    - [{}, {}, {}]\n    - [{}, {}, {}]\n",
      k.width, k.height, k.fx, k.fy, k.cx, k.cy, k.min_range, k.max_range, frame.depth_scale, t.x(), t.y(), t.z(),
      R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  std::ofstream out(dir / "camera.yaml", std::ios::binary);
  out << text;
  if (!out) throw InputError((dir / "camera.yaml").string(), "", "cannot write file");
}

void prepareOutputDir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir)) throw InputError(dir.string(), "--out", "exists and is not a folder");
    if (!fs::is_empty(dir) && !force) {
      throw InputError(dir.string(), "--out", "folder exists and is not empty; pass --force to write into it");
    }
  } else if (!fs::create_directories(dir, ec) || ec) {
    throw InputError(dir.string(), "--out", "cannot create folder: " + ec.message());
  }
  // Probe writability now rather than failing after minutes of work.
  const fs::path probe = dir / ".singulate_write_probe";
  {
    std::ofstream out(probe);
    if (!out) throw InputError(dir.string(), "--out", "folder is not writable");
  }
  fs::remove(probe, ec);
}

}  // namespace singulate
