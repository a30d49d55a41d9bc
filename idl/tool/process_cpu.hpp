#pragma once
// CPU time (user + system) of the whole calling process so far, s: what the
// processes' machine.txt files report beside their stage times.
#include <sys/resource.h>

namespace mcq::tool {

inline double processCpu_s() {
  rusage ru{};
  ::getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

}  // namespace mcq::tool
