#pragma once
// The final arrangement seen from straight above (the paper's Fig. 8 analogue): a
// render of the arrangement area alone, at kArrangementPixelsPerMetre, so that each
// item is recognisable, with every item in the area labelled with its id and type and
// the slot centres marked. Table, floor and items in ideal colour, no robot; a renderer
// of its own, so the head camera is untouched.

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/world/scene.h"

namespace singulate::sim {

/// Scale of the arrangement picture at the table's height: 2 px per millimetre.
inline constexpr double kArrangementPixelsPerMetre = 2000.0;

/// The picture of the area spanned by `slots_B` (slot centres, base frame) plus a margin
/// of `spacing_m` on every side. `labelled_ids` are drawn with their id and type.
cv::Mat drawArrangement(const Scene& scene, const std::vector<Eigen::Vector2d>& slots_B, double spacing_m,
                        const std::vector<int>& labelled_ids);

/// drawArrangement written as a PNG. Throws InputError(path, "--out", ...) when it cannot.
void writeArrangementPicture(const Scene& scene, const std::vector<Eigen::Vector2d>& slots_B, double spacing_m,
                             const std::vector<int>& labelled_ids, const std::filesystem::path& path);

}  // namespace singulate::sim
