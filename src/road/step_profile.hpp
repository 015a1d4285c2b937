#pragma once
// A piecewise-constant function of arc length: each value holds from its start s
// up to the next start. Speed limits and lane widths change at discrete points
// (lane boundaries), so this is exact for them and costs one binary search.
#include <algorithm>
#include <cassert>
#include <functional>
#include <vector>

namespace advroad {

template <typename T, typename Equal = std::equal_to<T>>
class StepProfile {
 public:
  // `value` holds from s on. Starts must not decrease; a repeated start overwrites
  // (the later point wins, as for the first point of the next lane).
  void set_from(double s, const T& value) {
    assert(starts_.empty() || s >= starts_.back());
    if (!starts_.empty() && s == starts_.back()) {
      values_.back() = value;
      if (values_.size() > 1 && Equal{}(values_[values_.size() - 2], value)) pop();
      return;
    }
    if (!values_.empty() && Equal{}(values_.back(), value)) return;
    starts_.push_back(s);
    values_.push_back(value);
  }

  // Value at s; before the first start the first value holds. Requires !empty().
  const T& at(double s) const {
    assert(!values_.empty());
    const auto after = std::upper_bound(starts_.begin(), starts_.end(), s);
    const auto index = after == starts_.begin() ? 0 : (after - starts_.begin()) - 1;
    return values_[static_cast<std::size_t>(index)];
  }

  // Forgets the steps that ended before s; values at s and beyond are unchanged.
  void drop_before(double s) {
    const auto after = std::upper_bound(starts_.begin(), starts_.end(), s);
    if (after - starts_.begin() <= 1) return;
    const auto first_kept = after - 1;
    const auto count = first_kept - starts_.begin();
    starts_.erase(starts_.begin(), first_kept);
    values_.erase(values_.begin(), values_.begin() + count);
  }

  bool empty() const { return values_.empty(); }
  std::size_t size() const { return values_.size(); }

 private:
  void pop() {
    starts_.pop_back();
    values_.pop_back();
  }
  std::vector<double> starts_;
  std::vector<T> values_;
};

}  // namespace advroad
