#pragma once
// The controllers' solves of one co-simulation step, in parallel: a fixed set of
// worker threads that each take the next vehicle until all are solved. SUMO is never
// called from them (controlled_vehicle.hpp). The vehicles' results do not depend on
// the number of threads nor on which thread takes which vehicle: each solve uses its
// own controller (its own Ipopt application, tag counter and linear-solver state:
// mpc/ipopt_tags.hpp) and its own plant only.
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace advroad {

class ControlledVehicle;

class SolvePool {
 public:
  // `threads` < 1: one per core. One thread solves on the caller's thread.
  explicit SolvePool(int threads);
  ~SolvePool();
  SolvePool(const SolvePool&) = delete;
  SolvePool& operator=(const SolvePool&) = delete;

  // Calls solve() of each vehicle once; returns when all are done.
  void solve(const std::vector<ControlledVehicle*>& vehicles);
  int threads() const { return threads_; }

 private:
  void work();
  void drain();

  int threads_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::vector<ControlledVehicle*>* batch_ = nullptr;
  std::size_t next_ = 0, finished_ = 0;
  long generation_ = 0;
  bool stopping_ = false;
};

}  // namespace advroad
