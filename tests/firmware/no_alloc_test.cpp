// SPDX-License-Identifier: Apache-2.0
// Allocation-free control step: the global allocation functions (malloc family and every operator
// new/delete) are replaced by counting versions, and 10,000 closed-loop steps of each scheme and scalar
// type must not allocate once. Eigen's own runtime malloc check is armed as a second guard.
// A standalone program (not CppUTest): CppUTest's leak detector replaces operator new itself.
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "ntoa/ntoa.hpp"
#include "ntoa/task/paper_scenes.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
void note() {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void free(void* p) {
  if (p != nullptr) note();
  __libc_free(p);
}
}

void* operator new(std::size_t n) {
  note();
  if (void* p = __libc_malloc(n == 0 ? 1 : n)) return p;
  std::abort();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept {
  if (p != nullptr) note();
  __libc_free(p);
}
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }

namespace {

constexpr int kSteps = 10000;

struct Arm {
  Arm() {
    g_allocations = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_armed = true;
  }
  ~Arm() {
    g_armed = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
};

// Steps the controller along the paper's circle on a joint integrator; returns allocations seen.
template <typename Scalar>
long allocations_during_steps(const ntoa::SchemeParams<double>& params, const ntoa::Obstacle<double>& obstacle) {
  ntoa::NtoaController<ntoa::Pa10Model<Scalar>, 2> controller;
  ntoa::ObstacleSet<Scalar, 2> obstacles;
  obstacles.add(obstacle.cast<Scalar>());
  if (controller.configure(ntoa::pa10_model<Scalar>(), params.cast<Scalar>(), obstacles) != ntoa::ConfigStatus::ok) {
    return -1;
  }
  const ntoa::CirclePath path = ntoa::paper_circle();
  ntoa::Vector<Scalar, 7> theta = ntoa::scalar_cast<Scalar>(ntoa::paper_initial_joints());
  const Scalar h = ntoa::lit<Scalar>(1e-3);
  long seen = 0;
  {
    Arm arm;
    for (int k = 0; k < kSteps; ++k) {
      const double t = k * 1e-3;
      const ntoa::StepInput<Scalar, 7> in{theta, ntoa::scalar_cast<Scalar>(path.position_m(t)),
                                          ntoa::scalar_cast<Scalar>(path.velocity_mps(t)),
                                          ntoa::Vector3<Scalar>::Zero()};
      const auto r = controller.step(in, h);
      theta += h * r.qd_radps;
    }
    seen = g_allocations.load();
  }
  return seen;
}

}  // namespace

int main() {
  // Positive control: the counters must see an allocation made while armed, or this test proves nothing.
  {
    Arm arm;
    int* volatile probe = new int(1);
    delete probe;
    void* volatile raw = std::malloc(16);
    std::free(raw);
    if (g_allocations.load() != 4) {
      g_armed = false;
      std::printf("FAIL: counting allocator saw %ld of 4 probe calls\n", g_allocations.load());
      return 1;
    }
  }
  const ntoa::EscapeProfile<double> escape = ntoa::paper_escape_profile();
  const struct {
    const char* name;
    ntoa::SchemeParams<double> params;
  } schemes[] = {{"mvn", ntoa::SchemeParams<double>::mvn()},
                 {"lee-buss", ntoa::SchemeParams<double>::lee_buss(1.0, escape)},
                 {"ntoa", ntoa::SchemeParams<double>::ntoa(10.0, 10.0, 1.0, escape)}};
  const struct {
    const char* name;
    ntoa::Obstacle<double> obstacle;
  } scenes[] = {{"point", ntoa::paper_point_obstacle()}, {"window", ntoa::paper_window_obstacle()}};
  int failures = 0;
  for (const auto& scene : scenes) {
    for (const auto& s : schemes) {
      const long d = allocations_during_steps<double>(s.params, scene.obstacle);
      const long f = allocations_during_steps<float>(s.params, scene.obstacle);
      const long q = allocations_during_steps<ntoa::Q32>(s.params, scene.obstacle);
      std::printf("%-6s %-8s: %d steps, allocations double %ld, float %ld, Q31.32 %ld\n", scene.name, s.name, kSteps, d,
                  f, q);
      failures += (d != 0) + (f != 0) + (q != 0);
    }
  }
  std::printf("%s\n", failures == 0 ? "PASS: no allocation in any control step" : "FAIL: the control step allocated");
  return failures == 0 ? 0 : 1;
}
