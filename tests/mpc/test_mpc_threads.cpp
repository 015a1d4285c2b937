// A controller's results must not depend on the threads its solves run on: a fleet's
// solve pool hands each vehicle to whichever thread is free (plugin/solve_pool.hpp).
// Ipopt 3.11 tags its vectors and matrices from a counter per thread and trusts an
// unchanged tag to mean an unchanged value (src/mpc/ipopt_tags.hpp).
#include <gtest/gtest.h>

#include <coin/IpDenseVector.hpp>

#include <condition_variable>
#include <cstring>
#include <functional>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "mpc/controller.hpp"
#include "mpc/ipopt_tags.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

using mpc_test::kinematic_plant;
using mpc_test::SegmentRoad;

// A thread that runs one task at a time, as long as it lives.
class SolveThread {
 public:
  SolveThread() : thread_([this] { loop(); }) {}
  ~SolveThread() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  // Runs `task` on this thread and waits for it.
  void run(const std::function<void()>& task) {
    std::unique_lock lock(mutex_);
    task_ = &task;
    wake_.notify_all();
    done_.wait(lock, [&] { return task_ == nullptr; });
  }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stopping_ || task_ != nullptr; });
      if (stopping_) return;
      (*task_)();
      task_ = nullptr;
      done_.notify_all();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void()>* task_ = nullptr;
  bool stopping_ = false;
  std::thread thread_;
};

struct ThreadedVehicle {
  MpcController controller;
  PathState<double> x;
  Input<double> last{0.0, 0.0};
  std::vector<MpcStepResult> results;
};

MpcConfig bend_config() {
  MpcConfig c;
  c.horizon_s = 2.0;
  c.terminal = TerminalVariant::dd_adaptive;
  return c;
}

// Where thread_of puts every vehicle of a step: all of them solved at the same time,
// each on a new thread of its own (as the fleet's solve pool does).
constexpr int kAllAtOnce = -2;

// `vehicles` closed loops on a bend, stepped together; step k of vehicle i is solved on
// thread thread_of(k, i), on a new thread where that is -1, or with the step's other
// vehicles at once where it is kAllAtOnce.
std::vector<std::vector<MpcStepResult>> run_fleet(int vehicles, int steps, std::vector<SolveThread>& workers,
                                                  const std::function<int(int, int)>& thread_of) {
  const SegmentRoad road({{30.0, 0.0}, {40.0, 0.05}, {30.0, -0.04}, {200.0, 0.0}}, 10.0, 12.0);
  const VehicleParams car;
  std::vector<std::unique_ptr<ThreadedVehicle>> fleet;
  for (int i = 0; i < vehicles; ++i)
    fleet.push_back(std::make_unique<ThreadedVehicle>(
        ThreadedVehicle{MpcController(bend_config(), car), {2.0 * i, 0.0, 0.0, 1.0 + i}, {0.0, 0.0}, {}}));
  for (int k = 0; k < steps; ++k) {
    std::vector<std::thread> at_once;
    for (int i = 0; i < vehicles; ++i) {
      ThreadedVehicle& v = *fleet[i];
      const int t = thread_of(k, i);
      const auto solve = [&v, &road] { v.results.push_back(v.controller.step(v.x, v.last, road)); };
      if (t == kAllAtOnce) at_once.emplace_back(solve);
      else if (t < 0) std::thread(solve).join();  // a new thread, its tag counter at its start
      else workers[t].run(solve);
    }
    for (std::thread& thread : at_once) thread.join();
    for (const auto& v : fleet) {
      v->last = v->results.back().input;
      v->x = kinematic_plant(v->x, v->last, road, car.wheelbase, v->controller.config().ts);
    }
  }
  std::vector<std::vector<MpcStepResult>> out;
  for (const auto& v : fleet) out.push_back(v->results);
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const std::vector<std::vector<MpcStepResult>>& reference,
                 const std::vector<std::vector<MpcStepResult>>& other, const char* what) {
  ASSERT_EQ(other.size(), reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    ASSERT_EQ(other[i].size(), reference[i].size());
    for (std::size_t k = 0; k < reference[i].size(); ++k) {
      const MpcStepResult& a = reference[i][k];
      const MpcStepResult& b = other[i][k];
      ASSERT_TRUE(same_bits(a.input.a, b.input.a) && same_bits(a.input.delta, b.input.delta) &&
                  same_bits(a.candidate_violation, b.candidate_violation) && a.iterations == b.iterations &&
                  a.status == b.status)
          << what << ": vehicle " << i << " step " << k << ": a " << a.input.a << " / " << b.input.a << ", delta "
          << a.input.delta << " / " << b.input.delta << ", iterations " << a.iterations << " / " << b.iterations;
    }
  }
}

// The reference solves every step on one thread. A new thread for every step starts
// its tag counter afresh each time: without a counter per application, the second
// solve's objects got the first one's tags and Ipopt took stale cached values for
// theirs (measured: vehicle 0 at step 25 took 6 iterations instead of 4, a differed in
// the 11th digit, and every later step in the last digits).
TEST(MpcThreads, ResultsAreTheSameOnWhicheverThreadEachStepIsSolved) {
  constexpr int kVehicles = 3, kSteps = 80;
  std::vector<SolveThread> workers(3);
  const auto reference = run_fleet(kVehicles, kSteps, workers, [](int, int) { return 0; });
  expect_same(reference, run_fleet(kVehicles, kSteps, workers, [](int, int) { return -1; }), "a new thread per step");
  std::mt19937 rng(7);
  std::vector<int> assignment(kVehicles * kSteps);
  for (int& t : assignment) t = static_cast<int>(rng() % workers.size());
  expect_same(reference,
              run_fleet(kVehicles, kSteps, workers, [&](int k, int i) { return assignment[k * kVehicles + i]; }),
              "shuffled over 3 threads");
}

// The vehicles of a step solved at the same time, each on its own thread: nothing one
// controller's solve uses (Ipopt's application, the LDL^T, the terminal set) is changed
// by another's. The ThreadSanitizer build (tools/test --thread-sanitize) watches it.
TEST(MpcThreads, ResultsAreTheSameWhenTheVehiclesOfAStepAreSolvedAtOnce) {
  constexpr int kVehicles = 3, kSteps = 40;
  std::vector<SolveThread> workers(1);
  const auto reference = run_fleet(kVehicles, kSteps, workers, [](int, int) { return 0; });
  expect_same(reference, run_fleet(kVehicles, kSteps, workers, [](int, int) { return kAllAtOnce; }), "all at once");
}

// The tags Ipopt gives while a scope lives come from its counter, on any thread.
TEST(MpcThreads, AnIpoptTagScopeTagsFromItsOwnCounter) {
  Ipopt::SmartPtr<Ipopt::DenseVectorSpace> space = new Ipopt::DenseVectorSpace(2);
  mpc::IpoptTagCounter counter;
  std::vector<unsigned> tags;
  std::vector<SolveThread> workers(2);
  for (int round = 0; round < 4; ++round) {
    workers[round % 2].run([&] {
      const mpc::IpoptTagScope scope(counter);
      Ipopt::SmartPtr<Ipopt::DenseVector> v = space->MakeNewDenseVector();
      v->Set(1.0);
      tags.push_back(v->GetTag());
    });
  }
  for (std::size_t i = 1; i < tags.size(); ++i) EXPECT_GT(tags[i], tags[i - 1]) << "round " << i;
}

}  // namespace
}  // namespace advroad
