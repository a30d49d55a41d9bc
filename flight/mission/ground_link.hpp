#pragma once
// The flight's watch of its ground link, on mission time and without a
// clock: the ground's heartbeats go in (each carrying the stamp of the newest
// flight status the ground had received), the control step's time goes in,
// and out come the link's changes and, if so tuned, the time to turn home.
//
// The link is proven up to the newest echoed stamp: a heartbeat that echoes
// the status stamped t says the ground heard the flight at t and the flight
// hears the ground now, both directions at once. At mission time t the link
// is lost when t - proof > lost_after_s, and restored when a heartbeat brings
// the proof back within lost_after_s. Since the proof is a stamp of the
// flight's own clock, a lockstep run judges it on simulated time; the process
// layer makes the arrival of the heartbeats deterministic by waiting (bounded,
// wall time) at the step where a loss would be declared (flight/app).
//
// Armed only while a mission is flown, and only once a heartbeat has been
// heard: before the start the vehicle is on the ground and nothing is to be
// decided; the start command itself came over the link, so at the start the
// link counts as proven at the start's time. A flight that never hears a
// heartbeat (a ground without a recorder) is not watched. After the mission's
// end nothing is judged (the record ends with the mission).
#include <optional>
#include <string>

namespace mcq::mission {

struct GroundLinkConfig {
  double lost_after_s = 5.0;   // no proof of the link for this long of mission time: lost
  bool home_on_loss = false;   // false: keep exploring; true: turn home home_after_s after a loss
  double home_after_s = 30.0;  // mission time from the loss to the turn home, s (>= 0)
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class GroundLinkWatch {
 public:
  enum class Change { None, Lost, Restored };
  struct Update {
    Change change = Change::None;
    bool turn_home = false;   // home_on_loss and lost for home_after_s (once per loss)
    double silent_s = 0.0;    // mission time since the proof, s
  };

  explicit GroundLinkWatch(GroundLinkConfig config = {});
  const GroundLinkConfig& config() const { return config_; }

  // A heartbeat of the ground echoing the flight status stamped echo_t_s
  // (0 or less: the ground has heard no status yet).
  void onHeartbeat(double echo_t_s);
  // The mission was started at t_s (the start command came over the link).
  void missionStarted(double t_s);
  // The mission is over: nothing is judged any more.
  void missionEnded() { armed_ = false; running_ = false; }

  // Whether update(t_s) would declare the link lost now (the process layer
  // waits for a late heartbeat before it steps, in lockstep).
  bool lossDue(double t_s) const;
  // Every control step, with its mission time.
  Update update(double t_s);

  bool armed() const { return armed_; }
  bool lost() const { return lost_; }
  bool heard() const { return heard_; }
  double proof_s() const { return proof_s_; }
  double lostAt_s() const { return lost_at_s_; }
  unsigned losses() const { return losses_; }

 private:
  GroundLinkConfig config_;
  bool heard_ = false;     // a heartbeat has been had
  bool running_ = false;   // a mission is flown
  bool armed_ = false;     // running_ and heard_
  bool lost_ = false;
  bool home_sent_ = false;
  double proof_s_ = 0.0;   // the link is proven up to this mission time
  double lost_at_s_ = 0.0;
  unsigned losses_ = 0;
};

const char* toString(GroundLinkWatch::Change c);

}  // namespace mcq::mission
