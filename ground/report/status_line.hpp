#pragma once
// The one-line status of `mcq_ground watch`. Pure: the caller passes the
// latest telemetry and how long ago it arrived.
#include <string>

#include <Eigen/Core>

namespace mcq::ground {

struct StatusView {
  std::string phase;             // "explore", ... (printed upper case)
  double mission_time_s = 0.0;
  double time_budget_s = 0.0;    // <= 0: no progress bar
  double battery_soc = 0.0;      // 0..1; non-finite prints "--"
  double explored_volume_m3 = 0.0;
  double distance_from_base_m = 0.0;
  bool goal_valid = false;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  std::string goal_kind;         // "direct", "reposition", "home"
  bool link_lost = false;        // no telemetry within the deadline
  double since_last_telemetry_s = 0.0;
};

// Exactly `width` characters (padded or cut; width < 1 means 1), no newline,
// so it can overwrite the previous line after '\r'. Layout:
//   EXPLORE  312/900 s [#####.....]  bat 78%  vol 1234 m3  base 56.2 m  goal direct (12.3, -4.0, 1.5)
// The bar takes the room left (up to 30 cells) and is dropped below 5 cells.
// A lost link renders as "LINK LOST (no telemetry for 12.3 s)" + last phase.
std::string renderStatusLine(const StatusView& view, int width);

}  // namespace mcq::ground
