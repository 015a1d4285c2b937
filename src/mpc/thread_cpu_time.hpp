#pragma once
// The CPU time the calling thread has used, in seconds. Unlike the wall clock it does
// not run on while the thread waits for a core, so it tells a solve's own cost on a
// loaded machine: the gate bounds it, the wall-clock solve time is only shown.
#include <time.h>

namespace advroad::mpc {

inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace advroad::mpc
