#pragma once
// `mcq_ground watch`: the live one-line display of MissionStatus.
#include <atomic>
#include <cstdio>

#include "app/outcome.hpp"

namespace mcq::ground::app {

struct WatchConfig {
  int domain_id = 0;
  bool once = false;               // print the first status and exit
  double timeout_s = 0.0;          // > 0: stop after this wall time (with once: exit 2 if none)
  double link_lost_after_s = 3.0;  // "LINK LOST" after this long without status
  int width = 0;                   // <= 0: the terminal's width, else 120
  bool in_place = true;            // '\r' refresh (a terminal); false: one line per update
};

Outcome runWatch(const WatchConfig& config, const std::atomic<bool>& stop, std::FILE* out);

}  // namespace mcq::ground::app
