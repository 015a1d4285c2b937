// advroad replaces Ipopt 3.11's getrusage-based CpuTime() and SysTime() by a
// monotonic clock (src/mpc/ipopt_interposition.cpp). These tests check that libipopt
// itself uses the replacement, not only code compiled against its header, and that the
// thread CPU clock the controller records beside it (mpc/thread_cpu_time.hpp) leaves
// out the time a thread does not run.
#include <gtest/gtest.h>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <coin/IpUtils.hpp>
#include <dlfcn.h>

#include "mpc/thread_cpu_time.hpp"

#include <atomic>
#include <chrono>
#include <thread>

namespace advroad {
namespace {

// min (x - 1)^2, x in [-10, 10]; every objective evaluation sleeps, so the solve takes
// wall time but almost no CPU time.
class SleepyQuadratic final : public Ipopt::TNLP {
 public:
  static constexpr auto kSleep = std::chrono::milliseconds(5);
  int evaluations = 0;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = 1;
    m = 0;
    nnz_jac = 0;
    nnz_h = 1;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index, Ipopt::Number*,
                       Ipopt::Number*) override {
    x_l[0] = -10.0;
    x_u[0] = 10.0;
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    x[0] = -5.0;
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    std::this_thread::sleep_for(kSleep);
    ++evaluations;
    f = (x[0] - 1.0) * (x[0] - 1.0);
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    g[0] = 2.0 * (x[0] - 1.0);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Number*) override { return true; }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index*, Ipopt::Index*,
                  Ipopt::Number*) override {
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index, const Ipopt::Number*,
              bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      iRow[0] = 0;
      jCol[0] = 0;
    } else {
      values[0] = 2.0 * obj_factor;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}
};

TEST(IpoptClock, TheDynamicLinkerBindsIpoptsClockToTheReplacement) {
  void* libipopt = dlopen("libipopt.so.1", RTLD_LAZY | RTLD_NOLOAD);
  ASSERT_NE(libipopt, nullptr) << "libipopt is not loaded";
  void* own = dlsym(libipopt, "_ZN5Ipopt7CpuTimeEv");
  void* bound = dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv");
  dlclose(libipopt);
  ASSERT_NE(own, nullptr);
  EXPECT_EQ(bound, reinterpret_cast<void*>(&Ipopt::CpuTime));
  EXPECT_NE(bound, own) << "Ipopt's calls would still reach its getrusage clock";
}

TEST(IpoptClock, IpoptsCpuTimeOfASolveCountsTheTimeItWaited) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  ASSERT_EQ(app->Initialize(), Ipopt::Solve_Succeeded);
  Ipopt::SmartPtr<SleepyQuadratic> nlp = new SleepyQuadratic;
  ASSERT_EQ(app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp))), Ipopt::Solve_Succeeded);
  ASSERT_GT(nlp->evaluations, 0);
  const double slept = nlp->evaluations * std::chrono::duration<double>(SleepyQuadratic::kSleep).count();
  // getrusage would report almost nothing for time spent asleep.
  EXPECT_GE(app->Statistics()->TotalCpuTime(), 0.9 * slept);
  EXPECT_EQ(app->Statistics()->TotalSysTime(), 0.0);
}

TEST(ThreadCpuTime, LeavesOutTheTimeTheThreadSleepsAndOtherThreadsWork) {
  const double before_sleep = mpc::thread_cpu_seconds();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double slept = mpc::thread_cpu_seconds() - before_sleep;
  EXPECT_GE(slept, 0.0);
  EXPECT_LT(slept, 0.05) << "the thread's CPU time grew while it slept";

  // Both threads spin for 100 ms of wall time: a process-wide clock would count both
  // (up to twice the wall time on two free cores), the thread's clock only its own.
  std::atomic<bool> stop{false};
  std::thread other([&] {
    volatile double sink = 0.0;
    while (!stop) sink = sink + 1.0;
  });
  const auto wall_start = std::chrono::steady_clock::now();
  const double before_work = mpc::thread_cpu_seconds();
  volatile double sink = 0.0;
  while (std::chrono::steady_clock::now() - wall_start < std::chrono::milliseconds(100)) sink = sink + 1.0;
  const double worked = mpc::thread_cpu_seconds() - before_work;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  stop = true;
  other.join();
  EXPECT_GT(worked, 0.0);
  EXPECT_LE(worked, wall + 1e-3) << "more CPU time than wall time: not the thread's own clock";
}

}  // namespace
}  // namespace advroad
