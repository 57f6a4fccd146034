#pragma once
// Spots on the table the pile interaction has given up on: where actions kept failing
// or changing nothing. A spot is a centroid; a unit whose centroid lies within the
// radius of it (on the table, x and y) is at that spot.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace singulate::decision {

class FailedSpots {
 public:
  struct Spot {
    Eigen::Vector3d centroid_B;
    int times_given_up = 0;
    std::string why;  ///< why it was last given up on
  };

  explicit FailedSpots(double radius_m) : radius_m_(radius_m) {}

  /// Two centroids within the radius of each other on the table: one spot.
  bool sameSpot(const Eigen::Vector3d& a_B, const Eigen::Vector3d& b_B) const;
  /// The spot nearest centroid_B among those within the radius (the first recorded of
  /// equally near ones), or null. Counting and reading give-ups both use this one rule,
  /// so two spots closer than two radii never split a unit's count between them.
  const Spot* at(const Eigen::Vector3d& centroid_B) const;
  /// Counts `times` give-ups at the spot around centroid_B (a new spot there when none
  /// is within the radius), for the reason `why`.
  void giveUp(const Eigen::Vector3d& centroid_B, int times, std::string why);

  const std::vector<Spot>& spots() const { return spots_; }

 private:
  std::optional<std::size_t> nearest(const Eigen::Vector3d& centroid_B) const;

  double radius_m_;
  std::vector<Spot> spots_;
};

}  // namespace singulate::decision
