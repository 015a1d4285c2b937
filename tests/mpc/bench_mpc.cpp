// One warm MPC solve (dd-adaptive) on a curved synthetic road, N = 40, 180, 280.
// Each benchmark iteration is one closed-loop step: the kinematic plant advances
// (untimed) and the controller solves warm-started from its previous plan.
// Counters: Ipopt iterations per solve, median_ms = median wall time of the solve
// (MpcStepResult::solve_time_s), median_cpu_ms = median CPU time of the whole step()
// (warm start included), fallbacks. Run with --benchmark_repetitions=5.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "mpc/controller.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

// Alternating bends (R = 60 m and R = 30 m, both directions) between straights,
// repeated: the car keeps meeting curvature changes, speed limit 15 m/s.
mpc_test::SegmentRoad bench_road() {
  std::vector<mpc_test::SegmentRoad::Segment> segments;
  for (int i = 0; i < 60; ++i) {
    segments.push_back({80.0, 0.0});
    segments.push_back({50.0, 1.0 / 60.0});
    segments.push_back({40.0, 0.0});
    segments.push_back({40.0, -1.0 / 30.0});
  }
  return mpc_test::SegmentRoad(segments, 10.0, 15.0);
}

// CPU time of this thread: less sensitive than wall time to other processes
// sharing the two cores.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void BM_MpcWarmSolve(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  MpcConfig config = load_mpc_config(default_mpc_file());
  config.terminal = TerminalVariant::dd_adaptive;
  config.horizon_s = N * config.ts;
  // Extra Ipopt options for experiments: ADVROAD_BENCH_IPOPT="name=value,name=value";
  // linear_solver=ldlt|mumps sets mpc.linear_solver.
  if (const char* extra = std::getenv("ADVROAD_BENCH_IPOPT")) {
    std::stringstream list(extra);
    std::string item;
    while (std::getline(list, item, ','))
      if (const auto eq = item.find('='); eq != std::string::npos) {
        const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
        if (name == "linear_solver")
          config.linear_solver = parse_linear_solver(value);
        else
          config.ipopt_options.emplace_back(name, value);
      }
  }
  const VehicleParams car;
  const auto road = bench_road();
  MpcController controller(config, car);
  PathState<double> x{0.0, 0.0, 0.0, 8.0};
  Input<double> last{0.0, 0.0};
  auto advance = [&](const MpcStepResult& r) {
    last = r.input;
    x = mpc_test::kinematic_plant(x, r.input, road, car.wheelbase, config.ts);
  };
  for (int i = 0; i < 60; ++i) advance(controller.step(x, last, road));  // leave the cold start behind

  std::vector<double> times, cpu_times;
  long iterations = 0, fallbacks = 0;
  for (auto _ : state) {
    const double cpu0 = thread_cpu_seconds();
    const MpcStepResult r = controller.step(x, last, road);
    const double cpu1 = thread_cpu_seconds();
    state.PauseTiming();
    times.push_back(r.solve_time_s);
    cpu_times.push_back(cpu1 - cpu0);
    iterations += r.iterations;
    fallbacks += r.fallback != Fallback::none;
    advance(r);
    state.ResumeTiming();
  }
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  std::nth_element(cpu_times.begin(), cpu_times.begin() + cpu_times.size() / 2, cpu_times.end());
  state.counters["median_cpu_ms"] = 1e3 * cpu_times[cpu_times.size() / 2];
  state.counters["ipopt_iter"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  state.counters["median_ms"] = 1e3 * times[times.size() / 2];
  state.counters["fallbacks"] = static_cast<double>(fallbacks);
  state.counters["v_end"] = x.v;
}

// A fixed number of closed-loop steps, so that every run drives the same stretch of road.
BENCHMARK(BM_MpcWarmSolve)->Arg(40)->Arg(180)->Arg(280)->Unit(benchmark::kMillisecond)->Iterations(300);

}  // namespace
}  // namespace advroad

BENCHMARK_MAIN();
