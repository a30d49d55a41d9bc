#include "app/watcher.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <string>

#include "mcq_missionPubSubTypes.h"

#include "app/convert.hpp"
#include "app/dds_wait.hpp"
#include "app/ground_client.hpp"
#include "dds/node.hpp"
#include "dds/topics.hpp"
#include "report/status_line.hpp"

namespace mcq::ground::app {

namespace {
int terminalWidth(std::FILE* out) {
  winsize ws{};
  if (::ioctl(::fileno(out), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 10) return ws.ws_col - 1;
  return 120;
}
}  // namespace

Outcome runWatch(const WatchConfig& config, const std::atomic<bool>& stop, std::FILE* out) {
  dds::Node node(defaultIssuer() + "-watch", config.domain_id, dds::topology::Process::Ground);
  auto status = node.reader(dds::topics::kStatus);
  const int width = config.width > 0 ? config.width : terminalWidth(out);
  const bool has_deadline = config.timeout_s > 0.0;
  const auto deadline = has_deadline ? deadlineAfter(config.timeout_s) : Clock::time_point::max();

  msg::MissionStatus m;
  StatusSample last;
  bool any = false;
  bool shown_lost = false;
  auto last_rx = Clock::now();
  auto show = [&](const std::string& line) {
    if (config.in_place)
      std::fprintf(out, "\r%s", line.c_str());
    else
      std::fprintf(out, "%s\n", line.c_str());
    std::fflush(out);
  };

  while (!stop.load()) {
    bool fresh = false;
    while (status.take(m)) {
      last = fromMsg(m);
      fresh = true;
    }
    const auto now = Clock::now();
    if (fresh) {
      any = true;
      last_rx = now;
      shown_lost = false;
      show(renderStatusLine(toView(last, 0.0, false), width));
      if (config.once) {
        if (config.in_place) std::fprintf(out, "\n");
        return {kExitOk, ""};
      }
    }
    const double silent_s = std::chrono::duration<double>(now - last_rx).count();
    if (silent_s > config.link_lost_after_s && !config.once) {
      // Refresh the "for X s" count about once a second in place; once per
      // loss otherwise (so a log is not flooded).
      if (config.in_place || !shown_lost) {
        if (any) {
          show(renderStatusLine(toView(last, silent_s, true), width));
        } else {
          char buf[96];
          std::snprintf(buf, sizeof buf, "waiting for mission status (none for %.0f s)", silent_s);
          std::string line = buf;
          line.resize(static_cast<std::size_t>(std::max(1, width)), ' ');
          show(line);
        }
      }
      shown_lost = true;
    }
    if (now >= deadline) {
      if (config.in_place) std::fprintf(out, "\n");
      if (config.once) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", config.timeout_s);
        return {kExitNoAnswer, std::string("no mission status within ") + buf + " s"};
      }
      return {kExitOk, ""};
    }
    node.wait(std::chrono::milliseconds(config.in_place ? 500 : 250));
  }
  if (config.in_place) std::fprintf(out, "\n");
  return {kExitOk, ""};
}

}  // namespace mcq::ground::app
