#pragma once
// The PR2 gripper as the grasp planners see it (the URDF's collision boxes), top-down:
// each finger is a slab 1 cm thick along the closing axis and 2 cm wide across it whose
// tip reaches 1 cm below the tool frame and which rises 9 cm above it; the palm is a box
// 8 cm long along the closing axis and 5 cm across, its bottom 8 cm above the tool frame.

namespace singulate::planning {

inline constexpr double kPadThicknessM = 0.01;
inline constexpr double kPadWidthM = 0.02;
inline constexpr double kFingertipReachM = 0.01;
inline constexpr double kPalmAboveToolM = 0.08;
inline constexpr double kPalmHalfLengthM = 0.04;
inline constexpr double kPalmHalfWidthM = 0.025;

}  // namespace singulate::planning
