#include "autonomy/mission_log.hpp"

#include <filesystem>
#include <stdexcept>

#include "autonomy/append_file.hpp"
#include "mission/command.hpp"

namespace mcq::autonomy {

std::string csvQuote(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

MissionLog::MissionLog(const std::string& dir, bool append) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  bool had_log = false, had_events = false;
  if (append) {
    had_log = openToAppend(log_, dir + "/flight_log.csv");
    had_events = openToAppend(events_, dir + "/events.csv");
  } else {
    log_.open(dir + "/flight_log.csv");
    events_.open(dir + "/events.csv");
  }
  if (!log_ || !events_) throw std::runtime_error("cannot write the mission log in " + dir);
  if (!had_log)
    log_ << "t_s,phase,mission_time_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,yaw_rad,forward_speed_m_s,"
          "accel_m_s2,yaw_rate_rad_s,battery_soc,energy_used_J,power_W,energy_to_home_J,"
          "explored_volume_m3,distance_from_base_m,goal_kind,goal_x_m,goal_y_m,goal_z_m,"
          "frontiers_direct,frontiers_indirect,repositions,rejected_samples,near_hover_frac,"
          "ref_x_m,ref_y_m,ref_z_m,trajectory_time_s,thrust_min_m_s2,thrust_max_m_s2,"
          "tilt_ref_max_rad,tilt_ref_step_max_rad\n";
  if (!had_events) events_ << "t_s,code,text\n";
  log_.flush();
  events_.flush();
}

void MissionLog::record(const FlightStatus& s) {
  const auto& e = s.estimate;
  log_ << s.t_s << ',' << mission::toString(s.phase) << ',' << s.mission_time_s << ',' << e.p_W.x()
       << ',' << e.p_W.y() << ',' << e.p_W.z() << ',' << e.v_W.x() << ',' << e.v_W.y() << ','
       << e.v_W.z() << ',' << s.yaw_rad << ',' << s.forward_speed_m_s << ',' << s.accel_m_s2 << ','
       << s.yaw_rate_rad_s << ',' << s.battery.soc << ',' << s.battery.energy_used_J << ','
       << s.battery.power_W << ',' << s.energy_to_home_J << ',' << s.explored_volume_m3 << ','
       << s.distance_from_base_m << ',' << toString(s.goal_kind) << ',' << s.goal_W.x() << ','
       << s.goal_W.y() << ',' << s.goal_W.z() << ',' << s.frontiers_direct << ','
       << s.frontiers_indirect << ',' << s.repositions << ',' << s.rejected_samples << ','
       << s.near_hover_frac << ',' << s.p_ref_W.x() << ',' << s.p_ref_W.y() << ',' << s.p_ref_W.z()
       << ',' << s.trajectory_time_s << ',' << s.thrust_min_m_s2 << ',' << s.thrust_max_m_s2 << ','
       << s.tilt_ref_max_rad << ',' << s.tilt_ref_step_max_rad << '\n';
  log_.flush();
}

void MissionLog::event(double t_s, const std::string& code, const std::string& text) {
  events_ << t_s << ',' << csvQuote(code) << ',' << csvQuote(text) << '\n';
  events_.flush();
}

void MissionLog::summary(const FlightStatus& s, const std::string& extra) {
  // Through a temporary file and a rename: a reader (or a restarted flight's
  // next summary) never finds half of one.
  const std::string path = dir_ + "/summary.txt", tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    write(out, s, extra);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
}

void MissionLog::write(std::ostream& out, const FlightStatus& s, const std::string& extra) {
  out << "phase: " << mission::toString(s.phase) << "\n"
      << "mission_time_s: " << s.mission_time_s << "\n"
      << "explored_volume_m3: " << s.explored_volume_m3 << "\n"
      << "distance_from_base_m: " << s.distance_from_base_m << "\n"
      << "energy_used_J: " << s.battery.energy_used_J << "\n"
      << "battery_soc: " << s.battery.soc << "\n"
      << "repositions: " << s.repositions << "\n"
      << "rejected_samples: " << s.rejected_samples << "\n"
      << "near_hover_frac: " << s.near_hover_frac << "\n"
      << extra;
}

}  // namespace mcq::autonomy
