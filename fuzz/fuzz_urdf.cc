// libFuzzer harness: a URDF, parsed by urdfdom into the robot model.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "common/error.h"
#include "sim/robot/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Meshes resolve against an empty folder: a mesh reference is an input error, not a file read.
    singulate::sim::RobotModel::fromString(text, "<fuzz>", "/nonexistent");
  } catch (const singulate::InputError&) {
  }
  return 0;
}
