#pragma once
// Sparse correspondences for a pushed unit (paper Sec. V-C): Harris corners inside the
// target's pixel mask in the before image, tracked into the after image with pyramidal
// Lucas–Kanade optical flow, both ends lifted to 3-D with their depth (base frame).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/error.h"
#include "frame/frame.h"

namespace singulate::perception {

struct SparseCorrespondenceConfig {
  int max_corners = 300;            ///< most Harris corners kept
  double quality_level = 0.005;     ///< corner response relative to the strongest, (0, 1)
  double min_corner_distance_px = 4.0;  ///< between kept corners
  int harris_block_size = 3;        ///< neighbourhood of the corner response, pixels
  double harris_k = 0.04;           ///< Harris detector free parameter
  int mask_erosion_px = 2;          ///< shrink the target mask so silhouette corners (against the table) are skipped
  int lk_window_px = 15;            ///< LK search window side, pixels (odd); small items are ~30 px wide
  int lk_pyramid_levels = 3;        ///< pyramid levels above the base image
  int lk_max_iterations = 30;       ///< per level
  double lk_epsilon = 0.01;         ///< stop when the update is smaller, pixels
  double forward_backward_max_px = 1.0;  ///< drop tracks that do not return this close; 0 disables the check
  /// Start every track at the shift of the unit's pixel centroid instead of at no motion.
  /// On a repetitive texture (a checker) LK from no motion settles on the nearest period,
  /// forward and back alike; from the centroid shift it starts within a fraction of one.
  bool flow_from_centroid_shift = true;

  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("max_corners", max_corners);
    f("quality_level", quality_level);
    f("min_corner_distance_px", min_corner_distance_px);
    f("harris_block_size", harris_block_size);
    f("harris_k", harris_k);
    f("mask_erosion_px", mask_erosion_px);
    f("lk_window_px", lk_window_px);
    f("lk_pyramid_levels", lk_pyramid_levels);
    f("lk_max_iterations", lk_max_iterations);
    f("lk_epsilon", lk_epsilon);
    f("forward_backward_max_px", forward_backward_max_px);
    f("flow_from_centroid_shift", flow_from_centroid_shift);
  }
};

/// Pairs kept, row i of each array describing pair i.
struct SparseCorrespondences {
  Eigen::Matrix<double, Eigen::Dynamic, 3> p_before_B;  ///< (n x 3) metres, base frame
  Eigen::Matrix<double, Eigen::Dynamic, 3> p_after_B;   ///< (n x 3) metres, base frame
  Eigen::Matrix<double, Eigen::Dynamic, 2> uv_before;   ///< (n x 2) pixels (u right, v down)
  Eigen::Matrix<double, Eigen::Dynamic, 2> uv_after;    ///< (n x 2) pixels
  int num_corners = 0;  ///< corners found in the mask
  int num_tracked = 0;  ///< corners LK tracked (and that passed the forward-backward check)

  int size() const { return static_cast<int>(p_before_B.rows()); }
};

/// Finds corner pairs for the target. `before_pixels` are the target's pixel indices
/// (v * width + u) in the before frame; when `after_pixels` is not empty, a track must
/// end on one of them. Pairs without valid depth at either end are dropped. Throws
/// InputError for a bad config or frames of different sizes.
SparseCorrespondences findSparseCorrespondences(const Frame& before, const Frame& after,
                                                const std::vector<int>& before_pixels,
                                                const std::vector<int>& after_pixels,
                                                const SparseCorrespondenceConfig& config);

}  // namespace singulate::perception
