// SPDX-License-Identifier: Apache-2.0
// posix_clock.cpp - CLOCK_MONOTONIC in microseconds, absolute-time sleeps (clock_nanosleep, TIMER_ABSTIME) and the
// request for SCHED_FIFO and locked memory, saying what was refused (posix_clock.hpp).
#include "ntoa/hal/posix_clock.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cstring>

namespace ntoa::hal {

std::uint64_t monotonic_now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}

void sleep_until_us(std::uint64_t t_us) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_us / 1000000u);
  ts.tv_nsec = static_cast<long>((t_us % 1000000u) * 1000u);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void request_realtime(int priority, std::string& note) {
  note.clear();
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    note += std::string("SCHED_FIFO refused (") + std::strerror(errno) + "), running with normal scheduling; ";
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    note += std::string("mlockall refused (") + std::strerror(errno) + "), pages may fault in; ";
  }
  if (note.empty()) note = "SCHED_FIFO priority " + std::to_string(priority) + ", memory locked";
}

}  // namespace ntoa::hal
