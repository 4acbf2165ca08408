// ntoa-demo: the firmware controller driving a simulated PA10 (joint integrator, 1 kHz) along the
// paper's circle past its point obstacle and its window obstacle, for MVN, Lee & Buss and NTOA,
// in double and float. Prints the paper's two figures of merit per run: MAV of the Cartesian error and
// the minimum link-obstacle distance d_m against the 0.05 m safety distance.
#include <cstdio>
#include <cstring>

#include "ntoa/ntoa.hpp"
#include "ntoa/sim/joint_integrator.hpp"
#include "ntoa/sim/paper_scenarios.hpp"

namespace {

constexpr double kRateHz = 1000.0;

struct Scene {
  const char* name;
  ntoa::Obstacle<double> obstacle;
};

template <typename Scalar>
ntoa::sim::RunSummary run(const Scene& scene, const ntoa::SchemeParams<double>& p) {
  ntoa::NtoaController<Scalar, 7, 4, 1> controller;
  ntoa::ObstacleSet<Scalar, 1> obstacles;
  obstacles.add(scene.obstacle.cast<Scalar>());
  const ntoa::ConfigStatus status =
      controller.configure(ntoa::pa10_model<Scalar>(), p.cast<Scalar>(), obstacles);
  if (status != ntoa::ConfigStatus::ok) {
    std::fprintf(stderr, "ntoa-demo: configuration rejected: %s\n", ntoa::to_string(status));
    ntoa::sim::RunSummary failed;
    failed.failed = true;
    return failed;
  }
  return ntoa::sim::run_discrete(controller, ntoa::sim::paper_circle(), ntoa::sim::paper_initial_joints(), kRateHz);
}

void print_row(const char* scene, const char* scheme, const char* scalar, const ntoa::sim::RunSummary& s) {
  std::printf("%-7s %-9s %-7s %11.3e %11.3e %11.3e %9.4f %8.3f %s\n", scene, scheme, scalar, s.mav_error_m(0),
              s.mav_error_m(1), s.mav_error_m(2), s.min_distance_m, s.safety_violation_s,
              s.failed ? "FAILED" : (s.min_distance_m > 0.05 ? "clear" : "violates 0.05 m"));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::printf("usage: ntoa-demo\n  Runs MVN, Lee & Buss and NTOA (kP = kI = 10, kappa = 1) at 1 kHz on the PA10\n"
                "  past the paper's point and window obstacles, in double and float, and prints a table.\n");
    return 0;
  }
  if (argc > 1) {
    std::fprintf(stderr, "ntoa-demo: unknown argument '%s' (try --help)\n", argv[1]);
    return 2;
  }
  const ntoa::EscapeProfile<double> escape = ntoa::sim::paper_escape_profile();
  const Scene scenes[] = {{"point", ntoa::sim::paper_point_obstacle()}, {"window", ntoa::sim::paper_window_obstacle()}};
  const struct {
    const char* name;
    ntoa::SchemeParams<double> params;
  } schemes[] = {{"mvn", ntoa::SchemeParams<double>::mvn()},
                 {"lee-buss", ntoa::SchemeParams<double>::lee_buss(ntoa::sim::kPaperKappa, escape)},
                 {"ntoa", ntoa::SchemeParams<double>::ntoa(10.0, 10.0, ntoa::sim::kPaperKappa, escape)}};

  std::printf("PA10 + 0.20 m tool, circle r = 0.2 m in 10 s, 1 kHz discrete control, zero noise\n");
  std::printf("%-7s %-9s %-7s %11s %11s %11s %9s %8s\n", "scene", "scheme", "scalar", "MAV e_X m", "MAV e_Y m",
              "MAV e_Z m", "min d_m", "t<0.05s");
  bool avoidance_ok = true;
  for (const Scene& scene : scenes) {
    for (const auto& s : schemes) {
      const ntoa::sim::RunSummary d = run<double>(scene, s.params);
      const ntoa::sim::RunSummary f = run<float>(scene, s.params);
      print_row(scene.name, s.name, "double", d);
      print_row(scene.name, s.name, "float", f);
      if (s.params.uses_escape()) avoidance_ok = avoidance_ok && !d.failed && !f.failed && d.min_distance_m > 0.05 && f.min_distance_m > 0.05;
    }
  }
  std::printf("%s\n", avoidance_ok ? "avoidance schemes kept every link farther than 0.05 m"
                                   : "an avoidance scheme came closer than 0.05 m");
  return avoidance_ok ? 0 : 1;
}
