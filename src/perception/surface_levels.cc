#include "perception/surface_levels.h"

#include <fmt/format.h>

#include "common/yaml_fields.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace singulate::perception {
namespace {

// One occupied cell of the grid: its place and its height (its highest point's).
struct Cell {
  int ix = 0;
  int iy = 0;
  double height_m = 0.0;
  int region = -1;
};

std::int64_t cellKey(int ix, int iy) { return (static_cast<std::int64_t>(ix) << 32) ^ static_cast<std::uint32_t>(iy); }

}  // namespace

void SurfaceLevelsConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.check(cell_m >= 0.002 && cell_m <= 0.05, "cell_m", fmt::format("must be in [0.002, 0.05], got {}", cell_m));
  s.check(join_step_m > 0 && join_step_m <= 0.05, "join_step_m",
          fmt::format("must be in (0, 0.05], got {}", join_step_m));
  s.check(min_region_area_m2 >= 0 && min_region_area_m2 <= 0.01, "min_region_area_m2",
          fmt::format("must be in [0, 0.01], got {}", min_region_area_m2));
  s.check(min_points_per_cell >= 1 && min_points_per_cell <= 100, "min_points_per_cell",
          fmt::format("must be in [1, 100], got {}", min_points_per_cell));
}

SurfaceLevels surfaceLevels(const SpatialUnit& unit, const TablePlane& table, const SurfaceLevelsConfig& config) {
  Problems problems;
  config.validate(&problems, "<config>", "surface_levels");
  problems.throwIfAny();

  // Heights of the points per cell of the table's (x, y) grid.
  std::unordered_map<std::int64_t, std::size_t> index;
  std::vector<Cell> cells;
  std::vector<std::vector<double>> heights;
  for (int i = 0; i < unit.size(); ++i) {
    const Eigen::Vector3d p = unit.points_B.row(i).transpose();
    const int ix = static_cast<int>(std::floor(p.x() / config.cell_m));
    const int iy = static_cast<int>(std::floor(p.y() / config.cell_m));
    const auto [it, inserted] = index.try_emplace(cellKey(ix, iy), cells.size());
    if (inserted) {
      cells.push_back({ix, iy, 0.0, -1});
      heights.emplace_back();
    }
    heights[it->second].push_back(table.height(p));
  }
  std::vector<std::size_t> kept;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const std::vector<double>& h = heights[c];
    if (static_cast<int>(h.size()) < config.min_points_per_cell) continue;
    cells[c].height_m = *std::max_element(h.begin(), h.end());
    kept.push_back(c);
  }
  auto keptCell = [&](int ix, int iy) -> Cell* {
    const auto it = index.find(cellKey(ix, iy));
    if (it == index.end() || static_cast<int>(heights[it->second].size()) < config.min_points_per_cell) return nullptr;
    return &cells[it->second];
  };
  constexpr int kNeighbours[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};

  // Regions: flood fill over neighbours whose heights differ by at most join_step_m.
  std::vector<int> region_cells;
  std::vector<double> region_height_sum;
  std::vector<Eigen::Vector2d> region_xy_sum;
  for (std::size_t start : kept) {
    if (cells[start].region >= 0) continue;
    const int r = static_cast<int>(region_cells.size());
    region_cells.push_back(0);
    region_height_sum.push_back(0.0);
    region_xy_sum.emplace_back(Eigen::Vector2d::Zero());
    std::vector<Cell*> stack = {&cells[start]};
    cells[start].region = r;
    while (!stack.empty()) {
      Cell* c = stack.back();
      stack.pop_back();
      ++region_cells[static_cast<std::size_t>(r)];
      region_height_sum[static_cast<std::size_t>(r)] += c->height_m;
      region_xy_sum[static_cast<std::size_t>(r)] += config.cell_m * Eigen::Vector2d(c->ix + 0.5, c->iy + 0.5);
      for (const auto& d : kNeighbours) {
        Cell* n = keptCell(c->ix + d[0], c->iy + d[1]);
        if (n && n->region < 0 && std::abs(n->height_m - c->height_m) <= config.join_step_m) {
          n->region = r;
          stack.push_back(n);
        }
      }
    }
  }

  // Levels, and the step between the highest and the lowest.
  SurfaceLevels out;
  const double cell_area = config.cell_m * config.cell_m;
  out.top_area_m2 = static_cast<double>(kept.size()) * cell_area;
  // A region's interior: its cells whose four neighbours are in it too. A strip one cell
  // wide (a flank, a side face's edge) has none.
  std::vector<int> interior(region_cells.size(), 0);
  for (std::size_t c : kept) {
    const Cell& a = cells[c];
    bool inside = true;
    for (const auto& d : kNeighbours) {
      const Cell* b = keptCell(a.ix + d[0], a.iy + d[1]);
      inside = inside && b && b->region == a.region;
    }
    interior[static_cast<std::size_t>(a.region)] += inside;
  }
  std::vector<bool> is_level(region_cells.size());
  for (std::size_t r = 0; r < region_cells.size(); ++r) {
    is_level[r] = interior[r] > 0 && interior[r] * cell_area >= config.min_region_area_m2 - 1e-12;
  }
  double lowest = 0.0, highest = 0.0;
  std::size_t highest_region = 0;
  for (std::size_t r = 0; r < region_cells.size(); ++r) {
    if (!is_level[r]) continue;
    const double h = region_height_sum[r] / region_cells[r];
    ++out.levels;
    if (out.levels == 1 || h < lowest) lowest = h;
    if (out.levels == 1 || h > highest) {
      highest = h;
      highest_region = r;
    }
  }
  out.step_m = out.levels >= 2 ? highest - lowest : 0.0;
  if (out.levels == 0) return out;
  out.highest_m = highest;
  out.highest_xy_B = region_xy_sum[highest_region] / region_cells[highest_region];
  out.highest_area_m2 = region_cells[highest_region] * cell_area;
  for (std::size_t r = 0; r < region_cells.size(); ++r) {
    if (!is_level[r] || r == highest_region) continue;
    out.next_below_m = std::max(out.next_below_m, region_height_sum[r] / region_cells[r]);
  }
  return out;
}

}  // namespace singulate::perception
