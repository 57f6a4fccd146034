#include "perception/color.h"

#include <array>
#include <cmath>

namespace singulate::perception {
namespace {

// sRGB companding undone once per 8-bit value.
const std::array<float, 256>& linearTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t[static_cast<std::size_t>(i)] = static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  return table;
}

float labF(float t) {
  constexpr float kDelta3 = 216.0f / 24389.0f;
  return t > kDelta3 ? std::cbrt(t) : (24389.0f / 27.0f * t + 16.0f) / 116.0f;
}

}  // namespace

Eigen::Vector3f rgbToLab(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const auto& lin = linearTable();
  const float R = lin[r], G = lin[g], B = lin[b];
  // Linear sRGB to XYZ, normalised by the D65 white point.
  const float x = (0.4124564f * R + 0.3575761f * G + 0.1804375f * B) / 0.95047f;
  const float y = 0.2126729f * R + 0.7151522f * G + 0.0721750f * B;
  const float z = (0.0193339f * R + 0.1191920f * G + 0.9503041f * B) / 1.08883f;
  const float fx = labF(x), fy = labF(y), fz = labF(z);
  return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}

}  // namespace singulate::perception
