// libFuzzer harness: a recorded frame folder, read as `singulate segment --frame` reads
// it (camera.yaml, PNG decoding), then segmented. Input: camera.yaml, then "\n#---\n",
// then depth.png's bytes; rgb.png is a valid image of the size the seed corpus uses.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "common/error.h"
#include "common/random.h"
#include "frame/frame_io.h"
#include "fuzz/fuzz_input.h"
#include "perception/segmentation.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [camera_yaml, depth_png] = singulate::fuzz::splitTwo(data, size);
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = singulate::fuzz::scratchDir("frame");
    cv::imwrite((d / "rgb.png").string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar(40, 120, 200)));
    return d;
  }();
  singulate::fuzz::writeFile(dir / "camera.yaml", camera_yaml);
  singulate::fuzz::writeFile(dir / "depth.png", depth_png);
  try {
    const singulate::Frame frame = singulate::readFrame(dir);
    singulate::RandomGenerator rng(1);
    singulate::perception::segmentScene(frame, singulate::perception::SegmentationConfig{}, rng);
  } catch (const singulate::InputError&) {
  }
  return 0;
}
