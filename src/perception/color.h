#pragma once
// Colour distance used by the dense check and the stationary-unit test: CIE76
// delta-E in CIE L*a*b* (D65 white, sRGB input). One delta-E of about 2.3 is a just
// noticeable difference; the same surface under the same light stays within a few units.

#include <Eigen/Core>
#include <cstdint>

namespace singulate::perception {

/// L* (0..100), a*, b* of an 8-bit sRGB colour.
Eigen::Vector3f rgbToLab(std::uint8_t r, std::uint8_t g, std::uint8_t b);

/// CIE76 colour difference: Euclidean distance in L*a*b*.
inline float deltaE(const Eigen::Vector3f& lab1, const Eigen::Vector3f& lab2) { return (lab1 - lab2).norm(); }

}  // namespace singulate::perception
