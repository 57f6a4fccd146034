#include "decision/failed_spots.h"

namespace singulate::decision {

bool FailedSpots::sameSpot(const Eigen::Vector3d& a_B, const Eigen::Vector3d& b_B) const {
  return (a_B - b_B).head<2>().norm() <= radius_m_;
}

std::optional<std::size_t> FailedSpots::nearest(const Eigen::Vector3d& centroid_B) const {
  std::optional<std::size_t> best;
  double best_m = 0.0;
  for (std::size_t i = 0; i < spots_.size(); ++i) {
    const double d_m = (centroid_B - spots_[i].centroid_B).head<2>().norm();
    if (d_m <= radius_m_ && (!best || d_m < best_m)) {
      best = i;
      best_m = d_m;
    }
  }
  return best;
}

const FailedSpots::Spot* FailedSpots::at(const Eigen::Vector3d& centroid_B) const {
  const std::optional<std::size_t> i = nearest(centroid_B);
  return i ? &spots_[*i] : nullptr;
}

void FailedSpots::giveUp(const Eigen::Vector3d& centroid_B, int times, std::string why) {
  const std::optional<std::size_t> i = nearest(centroid_B);
  Spot& spot = i ? spots_[*i] : spots_.emplace_back(Spot{centroid_B, 0, {}});
  spot.times_given_up += times;
  spot.why = std::move(why);
}

}  // namespace singulate::decision
