#pragma once
// The flight stack's tuning: the library configurations mcq_flight flies
// with, and a YAML file (mcq_flight --config FILE) that overrides them.
//
// What a mission is (time budget, speed, the paper's exploration parameters
// n, r, theta, h_r, W_alpha, W_h, W_d) comes with the mission plan over DDS;
// this file is how the vehicle does it: map, D*+ costs, view points, APF,
// NMPC weights and bounds. flight/config/tuning.yaml lists every key with its
// default (a test keeps the two equal). No DDS here: unit-tested alone.
#include <stdexcept>
#include <string>

#include "autonomy/exploration_pipeline.hpp"
#include "autonomy/flight_stack.hpp"
#include "mission/ground_link.hpp"

namespace mcq::flight {

struct FlightTuning {
  autonomy::FlightStackConfig stack;
  autonomy::ExplorationPipelineConfig pipeline;
  mission::GroundLinkConfig ground_link;  // the link watch (docs/ground-link.md)
};

// A bad tuning file; what() is "FILE:LINE: FIELD: problem".
class TuningError : public std::runtime_error {
 public:
  TuningError(const std::string& source, int line, const std::string& field, const std::string& msg);
  const std::string& field() const { return field_; }
  int line() const { return line_; }

 private:
  std::string field_;
  int line_;
};

// What mcq_flight flies without a file.
FlightTuning defaultFlightTuning();

// Applies the keys of a YAML tuning document to `tuning`; keys not given keep
// their value. Unknown keys, wrong types, out-of-range values and
// configurations the libraries reject are TuningErrors naming the field; on
// error `tuning` is left unchanged. `source` names the text in messages.
void applyFlightTuningYaml(const std::string& text, const std::string& source, FlightTuning& tuning);
// The same, from a file (a missing or unreadable file is a TuningError).
void applyFlightTuningFile(const std::string& path, FlightTuning& tuning);

// The checks of a whole tuning (the libraries' validate() and what only the
// combination knows, e.g. the planner's cell being the map's times a power of
// two), for a tuning changed after it was read (mcq_flight's command-line map
// options). Throws TuningError naming the field; `source` names the origin.
void validateFlightTuning(const FlightTuning& tuning, const std::string& source);

// Every tunable key with its value in `tuning`, as a YAML document that
// applyFlightTuningYaml reads back to the same values (written to the mission
// log: what was flown).
std::string flightTuningYaml(const FlightTuning& tuning);

}  // namespace mcq::flight
