#pragma once
// The flight stack's own mission record, written as it flies (not only at the
// end): flight_log.csv (trajectory, explored volume, distance from base,
// forward velocity, acceleration, yaw rate, energy; 10 Hz), events.csv, and
// summary.txt at the end. Each row is flushed, so a crash loses nothing
// already written. The map (.bt) is written by the process next to these.

#include <fstream>
#include <string>

#include "autonomy/flight_stack.hpp"

namespace mcq::autonomy {

class MissionLog {
 public:
  // Creates the folder and the files; throws std::runtime_error naming the path.
  // append: a restarted flight goes on with the files of the earlier process
  // (never truncated; the header only in a file that is new or empty).
  explicit MissionLog(const std::string& dir, bool append = false);
  void record(const FlightStatus& s);
  void event(double t_s, const std::string& code, const std::string& text);
  void summary(const FlightStatus& s, const std::string& extra);
  const std::string& dir() const { return dir_; }

 private:
  static void write(std::ostream& out, const FlightStatus& s, const std::string& extra);
  std::string dir_;
  std::ofstream log_;
  std::ofstream events_;
};

// CSV quoting of a text field.
std::string csvQuote(const std::string& text);

}  // namespace mcq::autonomy
