#pragma once
// Evidence beyond motion: height steps inside one spatial unit's top surface.
//
// Items pushed together move as one, so no motion test can tell them apart; their tops,
// though, often sit at different heights (a box beside a flat toy, a jar beside floss).
// The unit's points are binned on the table in square cells; each cell's height is that of
// its highest point above the table, so a side face seen beside a top, whose points fall in
// the top's border cells, takes the top's height instead of forming a level of its own. Neighbouring cells (4-connected) whose
// heights differ by at most join_step_m belong to one region, so a flat or gently curved
// top is one region. A region's interior is its cells whose four neighbours are in it too;
// regions with an interior of at least min_region_area_m2 are the unit's levels, so the
// steep flank of a can, which breaks into strips one cell wide, is none. the step is the height
// difference between the highest and the lowest level. One item's top gives one level
// and no step; two items of different heights side by side give a step of their height
// difference.
//
// Frames: base frame B, metres. The cells lie on B's x-y plane, which the table nearly is;
// heights are measured from the table plane.

#include <Eigen/Core>

#include "common/error.h"
#include "common/yaml_fields.h"
#include "perception/segmentation.h"

namespace singulate::perception {

struct SurfaceLevelsConfig {
  double cell_m = 0.005;               ///< grid cell side, in [0.002, 0.05]
  double join_step_m = 0.005;          ///< neighbouring cells of one region differ by at most this, in (0, 0.05]
  double min_region_area_m2 = 1.0e-4;  ///< a region with at least this interior area is a level, in [0, 0.01]
  int min_points_per_cell = 2;         ///< cells with fewer points are left empty, in [1, 100]

  /// Appends a problem per invalid field; `file` and `path` name them.
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("cell_m", cell_m);
    f("join_step_m", join_step_m);
    f("min_region_area_m2", min_region_area_m2);
    f("min_points_per_cell", min_points_per_cell);
  }
};

struct SurfaceLevels {
  int levels = 0;       ///< regions of at least min_region_area_m2
  double step_m = 0.0;  ///< highest level's mean height minus the lowest's; 0 with one level
  double top_area_m2 = 0.0;  ///< area of the occupied cells
  /// The highest level (where there is one): the mean (x, y) of its cells' centres in B, its
  /// mean height above the table and its area; and the mean height of the next level down
  /// (0 with fewer than two levels). A push aimed at the highest level above the next one's
  /// top meets only the upper part (push_planner.h).
  Eigen::Vector2d highest_xy_B = Eigen::Vector2d::Zero();
  double highest_m = 0.0;
  double highest_area_m2 = 0.0;
  double next_below_m = 0.0;
};

/// The levels of `unit`'s top surface above `table`. Throws InputError for a bad config.
SurfaceLevels surfaceLevels(const SpatialUnit& unit, const TablePlane& table, const SurfaceLevelsConfig& config);

}  // namespace singulate::perception
