#include "solve_pool.hpp"

#include <algorithm>

#include "controlled_vehicle.hpp"

namespace advroad {

SolvePool::SolvePool(int threads)
    : threads_(threads >= 1 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()))) {
  // The caller's thread is one of the threads.
  for (int i = 1; i < threads_; ++i) workers_.emplace_back([this] { work(); });
}

SolvePool::~SolvePool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void SolvePool::solve(const std::vector<ControlledVehicle*>& vehicles) {
  if (workers_.empty() || vehicles.size() < 2) {
    for (ControlledVehicle* v : vehicles) v->solve();
    return;
  }
  {
    std::lock_guard lock(mutex_);
    batch_ = &vehicles;
    next_ = finished_ = 0;
    ++generation_;
  }
  start_.notify_all();
  drain();
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return finished_ == vehicles.size(); });
  batch_ = nullptr;
}

// Takes vehicles of the batch until none is left.
void SolvePool::drain() {
  for (;;) {
    ControlledVehicle* vehicle = nullptr;
    {
      std::lock_guard lock(mutex_);
      if (!batch_ || next_ >= batch_->size()) return;
      vehicle = (*batch_)[next_++];
    }
    vehicle->solve();  // noexcept: an error is kept in the vehicle
    bool last = false;
    {
      std::lock_guard lock(mutex_);
      last = ++finished_ == batch_->size();
    }
    if (last) done_.notify_all();
  }
}

void SolvePool::work() {
  long seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    drain();
  }
}

}  // namespace advroad
