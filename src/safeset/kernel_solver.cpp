#include "safeset/kernel_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

namespace advroad {
namespace {

// Everything about the inputs that depends only on the speed layer: the admissible
// (delta, a) pairs in search order, tan(delta)-based rates, the successor's speed.
struct SpeedLayer {
  double v = 0.0;
  std::vector<double> delta;       // per steering index m
  std::vector<double> rate1;       // steered_turn_rate(v, tan(delta_m))
  std::vector<double> v_half;      // per accel index n: v + ts/2 a_n (stages 2 and 3)
  std::vector<double> v_full;      // v + ts a_n (stage 4)
  std::vector<int> v_next;         // grid index of the successor speed, -1 if outside
  std::vector<double> rate2;       // [n * n_delta + m] = steered_turn_rate(v_half, tan(delta_m))
  std::vector<double> rate4;       // [n * n_delta + m] = steered_turn_rate(v_full, tan(delta_m))
  // Candidate inputs, packed m * n_accel + n, in search order: one list per kappa
  // for the disc game, a single list for the robust game.
  std::vector<std::vector<std::uint16_t>> order;
};

// Search order: steering closest to the steady-state steering first, then small
// accelerations, braking before accelerating. Grouped by steering so the stage-2
// values that do not depend on a are computed once per steering value.
std::vector<std::uint16_t> input_order(const KernelSpec& spec, const SpeedLayer& layer, const Axis& accel,
                                       double steer_target) {
  std::vector<int> steering(spec.n_delta);
  for (int m = 0; m < spec.n_delta; ++m) steering[m] = m;
  std::stable_sort(steering.begin(), steering.end(), [&](int x, int y) {
    return std::abs(layer.delta[x] - steer_target) < std::abs(layer.delta[y] - steer_target);
  });
  std::vector<int> accels(spec.n_accel);
  for (int n = 0; n < spec.n_accel; ++n) accels[n] = n;
  std::stable_sort(accels.begin(), accels.end(), [&](int x, int y) {
    const double ax = accel.value(x), ay = accel.value(y);
    return std::abs(ax) < std::abs(ay) || (std::abs(ax) == std::abs(ay) && ax < ay);
  });
  std::vector<std::uint16_t> order;
  for (int m : steering)
    for (int n : accels)
      if (layer.v_next[n] >= 0 && spec.admissible(layer.v, layer.delta[m], accel.value(n)))
        order.push_back(static_cast<std::uint16_t>(m * spec.n_accel + n));
  return order;
}

std::vector<SpeedLayer> build_layers(const KernelSpec& spec) {
  const Axis accel = spec.accel_axis();
  const Axis kappa = spec.kappa_axis();
  const double half = spec.ts / 2.0;
  const double L = spec.car.wheelbase;
  std::vector<SpeedLayer> layers(spec.v.n);
  for (int iv = 0; iv < spec.v.n; ++iv) {
    SpeedLayer& layer = layers[iv];
    layer.v = spec.v.value(iv);
    const double v = layer.v;
    const Axis steer = spec.delta_axis(v);
    std::vector<double> tan_delta(spec.n_delta);
    for (int m = 0; m < spec.n_delta; ++m) {
      layer.delta.push_back(steer.value(m));
      tan_delta[m] = std::tan(layer.delta[m]);
      layer.rate1.push_back(steered_turn_rate(v, tan_delta[m], L));
    }
    layer.rate2.resize(spec.n_accel * spec.n_delta);
    layer.rate4.resize(spec.n_accel * spec.n_delta);
    for (int n = 0; n < spec.n_accel; ++n) {
      const double a = accel.value(n);
      layer.v_half.push_back(rk4_stage(v, a, half));
      layer.v_full.push_back(rk4_stage(v, a, spec.ts));
      layer.v_next.push_back(spec.v.nearest(rk4_combine(v, a, a, a, a, spec.ts)));
      for (int m = 0; m < spec.n_delta; ++m) {
        layer.rate2[n * spec.n_delta + m] = steered_turn_rate(layer.v_half[n], tan_delta[m], L);
        layer.rate4[n * spec.n_delta + m] = steered_turn_rate(layer.v_full[n], tan_delta[m], L);
      }
    }
    if (spec.game == Game::disc) {
      for (int k = 0; k < spec.n_kappa; ++k) layer.order.push_back(input_order(spec, layer, accel, std::atan(kappa.value(k) * L)));
    } else {
      layer.order.push_back(input_order(spec, layer, accel, 0.0));
    }
  }
  return layers;
}

// One cell with one curvature: the RK4 stage values that depend on neither input.
struct CellKappa {
  double d, mu, v, kappa;
  double k1d, turn1, d2;
};

// Computes projected successors of one (cell, kappa) for inputs in search order,
// sharing the stage-2 trigonometry across accelerations of the same steering.
// Mirrors rk4_step() operation for operation, through the same pieces
// (rk4_stage, rk4_combine, steered_turn_rate, path_turn_rate).
class SuccessorStepper {
 public:
  SuccessorStepper(const KernelSpec& spec, const SpeedLayer& layer, const CellKappa& c)
      : spec_(spec), layer_(layer), c_(c) {}

  // Grid index of the successor of packed input `code`, or -1 when off the grid.
  std::int64_t successor(std::uint16_t code) {
    const int m = code / spec_.n_accel;
    const int n = code % spec_.n_accel;
    const double half = spec_.ts / 2.0;
    const double ts = spec_.ts;
    if (m != steering_) {
      steering_ = m;
      k1mu_ = layer_.rate1[m] - c_.turn1;
      const double mu2 = rk4_stage(c_.mu, k1mu_, half);
      sin2_ = std::sin(mu2);
      cos2_ = std::cos(mu2);
    }
    const int mn = n * spec_.n_delta + m;
    const double v2 = layer_.v_half[n];
    const double k2d = v2 * sin2_;
    const double k2mu = layer_.rate2[mn] - path_turn_rate(v2, cos2_, c_.d2, c_.kappa);
    const double d3 = rk4_stage(c_.d, k2d, half);
    const double mu3 = rk4_stage(c_.mu, k2mu, half);
    const double k3d = v2 * std::sin(mu3);
    const double k3mu = layer_.rate2[mn] - path_turn_rate(v2, std::cos(mu3), d3, c_.kappa);
    const double d4 = rk4_stage(c_.d, k3d, ts);
    const double mu4 = rk4_stage(c_.mu, k3mu, ts);
    const double v4 = layer_.v_full[n];
    const double k4d = v4 * std::sin(mu4);
    const double k4mu = layer_.rate4[mn] - path_turn_rate(v4, std::cos(mu4), d4, c_.kappa);
    const double d_next = rk4_combine(c_.d, c_.k1d, k2d, k3d, k4d, ts);
    const double mu_next = rk4_combine(c_.mu, k1mu_, k2mu, k3mu, k4mu, ts);
    const int id = spec_.d.nearest(d_next);
    const int imu = spec_.mu.nearest(mu_next);
    if (id < 0 || imu < 0) return -1;
    return spec_.index(id, imu, layer_.v_next[n]);
  }

 private:
  const KernelSpec& spec_;
  const SpeedLayer& layer_;
  const CellKappa& c_;
  int steering_ = -1;
  double k1mu_ = 0.0, sin2_ = 0.0, cos2_ = 0.0;
};

class KernelSolver {
 public:
  explicit KernelSolver(const KernelSpec& spec)
      : spec_(spec), layers_(build_layers(spec)), safe_(constraint_set(spec)) {
    kappa_.resize(spec.n_kappa);
    for (int k = 0; k < spec.n_kappa; ++k) kappa_[k] = spec.kappa_axis().value(k);
    sin_mu_.resize(spec.mu.n);
    cos_mu_.resize(spec.mu.n);
    for (int j = 0; j < spec.mu.n; ++j) {
      sin_mu_[j] = std::sin(spec.mu.value(j));
      cos_mu_[j] = std::cos(spec.mu.value(j));
    }
    const std::size_t slots = static_cast<std::size_t>(spec.cell_count()) * spec.n_kappa;
    witness_.assign(slots, -1);
    cursor_.assign(slots, 0);
  }

  Kernel run(const KernelProgress& progress) {
    const auto start = std::chrono::steady_clock::now();
    Kernel out;
    out.spec = spec_;
    std::vector<std::int64_t> live;
    for (std::int64_t c = 0; c < spec_.cell_count(); ++c)
      if (safe_[c]) live.push_back(c);
    out.stats.constraint_cells = static_cast<std::int64_t>(live.size());
    bool first = true;
    bool changed = true;
    while (changed) {
      changed = pass(live, first, out.stats.successor_evaluations);
      first = false;
      ++out.stats.passes;
      live.erase(std::remove_if(live.begin(), live.end(), [&](std::int64_t c) { return !safe_[c]; }), live.end());
      if (progress) progress(out.stats.passes, static_cast<std::int64_t>(live.size()));
    }
    out.stats.safe_cells = static_cast<std::int64_t>(live.size());
    out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.safe = std::move(safe_);
    return out;
  }

 private:
  bool is_safe(std::int64_t cell) const {
    return cell >= 0 && std::atomic_ref<std::uint8_t>(const_cast<std::uint8_t&>(safe_[cell])).load(std::memory_order_relaxed);
  }
  void remove(std::int64_t cell) { std::atomic_ref<std::uint8_t>(safe_[cell]).store(0, std::memory_order_relaxed); }

  CellKappa context(std::int64_t cell, double kappa) const {
    const int id = static_cast<int>(cell % spec_.d.n);
    const int imu = static_cast<int>((cell / spec_.d.n) % spec_.mu.n);
    const int iv = static_cast<int>(cell / (std::int64_t(spec_.d.n) * spec_.mu.n));
    CellKappa c;
    c.d = spec_.d.value(id);
    c.mu = spec_.mu.value(imu);
    c.v = layers_[iv].v;
    c.kappa = kappa;
    c.k1d = c.v * sin_mu_[imu];
    c.turn1 = path_turn_rate(c.v, cos_mu_[imu], c.d, kappa);
    c.d2 = rk4_stage(c.d, c.k1d, spec_.ts / 2.0);
    return c;
  }
  int layer_of(std::int64_t cell) const { return static_cast<int>(cell / (std::int64_t(spec_.d.n) * spec_.mu.n)); }

  // Disc game: resumes the search of (cell, kappa k) at the slot's cursor; true when
  // a safe successor was found (it becomes the witness).
  bool find_witness(std::int64_t cell, int k, std::int64_t& evaluations) {
    const std::size_t slot = static_cast<std::size_t>(cell) * spec_.n_kappa + k;
    const SpeedLayer& layer = layers_[layer_of(cell)];
    const std::vector<std::uint16_t>& order = layer.order[k];
    const CellKappa c = context(cell, kappa_[k]);
    SuccessorStepper stepper(spec_, layer, c);
    for (std::size_t pos = cursor_[slot]; pos < order.size(); ++pos) {
      ++evaluations;
      const std::int64_t next = stepper.successor(order[pos]);
      if (is_safe(next)) {
        cursor_[slot] = static_cast<std::uint16_t>(pos);
        witness_[slot] = static_cast<std::int32_t>(next);
        return true;
      }
    }
    cursor_[slot] = static_cast<std::uint16_t>(order.size());
    return false;
  }

  // Robust game: one input must keep every curvature's successor safe. Slot k of
  // the cell holds that input's successor for kappa k; slot 0's cursor the input.
  bool find_robust_witness(std::int64_t cell, std::int64_t& evaluations) {
    const std::size_t base = static_cast<std::size_t>(cell) * spec_.n_kappa;
    const SpeedLayer& layer = layers_[layer_of(cell)];
    const std::vector<std::uint16_t>& order = layer.order[0];
    std::vector<CellKappa> contexts;
    for (int k = 0; k < spec_.n_kappa; ++k) contexts.push_back(context(cell, kappa_[k]));
    for (std::size_t pos = cursor_[base]; pos < order.size(); ++pos) {
      bool all_safe = true;
      for (int k = 0; k < spec_.n_kappa && all_safe; ++k) {
        ++evaluations;
        SuccessorStepper stepper(spec_, layer, contexts[k]);
        const std::int64_t next = stepper.successor(order[pos]);
        all_safe = is_safe(next);
        witness_[base + k] = static_cast<std::int32_t>(next);
      }
      if (all_safe) {
        cursor_[base] = static_cast<std::uint16_t>(pos);
        return true;
      }
    }
    cursor_[base] = static_cast<std::uint16_t>(order.size());
    return false;
  }

  // Safe d-index extent [lo, hi] of every (mu, v) row, refreshed before each pass.
  // Rows only lose cells, so a stale extent is a superset: pruning stays sound.
  void refresh_row_extents() {
    const std::int64_t rows = std::int64_t(spec_.mu.n) * spec_.v.n;
    row_lo_.resize(rows);
    row_hi_.resize(rows);
#pragma omp parallel for schedule(static)
    for (std::int64_t row = 0; row < rows; ++row) {
      int lo = spec_.d.n, hi = -1;
      for (int id = 0; id < spec_.d.n; ++id)
        if (safe_[row * spec_.d.n + id]) lo = std::min(lo, id), hi = id;
      row_lo_[row] = lo;
      row_hi_[row] = hi;
    }
  }

  // Grid indices [first, last] that nearest() can give for x in [lo, hi], clamped
  // to the axis; empty (first > last) when the interval rounds off the grid.
  static std::pair<int, int> index_range(const Axis& axis, double lo, double hi) {
    const double t_lo = (lo - axis.start) / axis.step(), t_hi = (hi - axis.start) / axis.step();
    return {std::max(0, static_cast<int>(std::floor(t_lo + 0.5))), std::min(axis.n - 1, static_cast<int>(std::floor(t_hi + 0.5)))};
  }

  // A cheap, rigorous proof that no input keeps the cell safe against any
  // curvature: an interval enclosure of every RK4 stage and of the successor
  // (rates bounded by the largest speed, steering and curvature), checked against
  // the safe d-extent of every row the successor could land in. The margin of
  // 1e-9 dwarfs the rounding error of the stage arithmetic (~1e-15).
  bool provably_unsafe(std::int64_t cell) const {
    const ReducedState<double> z = spec_.cell_state(cell);
    const double margin = 1e-9, ts = spec_.ts;
    const double v_lo = z.v + ts * std::min(0.0, spec_.car.accel_min), v_hi = z.v + ts * std::max(0.0, spec_.car.accel_max);
    const double speed = std::max(std::abs(v_lo), std::abs(v_hi));
    const double d_reach = std::abs(z.d) + ts * speed;
    const double denom = 1.0 - d_reach * spec_.kappa_max;
    if (denom <= 0.1) return false;
    const double rate = speed * std::tan(spec_.steer_limit(z.v)) / spec_.car.wheelbase + spec_.kappa_max * speed / denom;
    const double spread = ts * rate + margin;
    const double mu_lo = z.mu - spread, mu_hi = z.mu + spread;
    if (mu_lo < -1.5 || mu_hi > 1.5) return false;  // keep sin monotone
    const double s_lo = std::sin(mu_lo), s_hi = std::sin(mu_hi);
    const double corners[] = {v_lo * s_lo, v_lo * s_hi, v_hi * s_lo, v_hi * s_hi};
    const double p_lo = *std::min_element(std::begin(corners), std::end(corners));
    const double p_hi = *std::max_element(std::begin(corners), std::end(corners));
    const auto [id_first, id_last] = index_range(spec_.d, z.d + ts * p_lo - margin, z.d + ts * p_hi + margin);
    if (id_first > id_last) return true;
    const auto [imu_first, imu_last] = index_range(spec_.mu, mu_lo, mu_hi);
    const auto [iv_first, iv_last] = index_range(spec_.v, v_lo - margin, v_hi + margin);
    for (int iv = iv_first; iv <= iv_last; ++iv)
      for (int imu = imu_first; imu <= imu_last; ++imu) {
        const std::int64_t row = imu + std::int64_t(spec_.mu.n) * iv;
        if (row_lo_[row] <= id_last && row_hi_[row] >= id_first) return false;
      }
    return true;
  }

  // Re-examines one live cell; returns false when it turned out unsafe.
  bool examine(std::int64_t cell, bool first, std::int64_t& evaluations) {
    const std::size_t base = static_cast<std::size_t>(cell) * spec_.n_kappa;
    if (spec_.game == Game::robust) {
      bool holds = !first;
      for (int k = 0; k < spec_.n_kappa && holds; ++k) holds = is_safe(witness_[base + k]);
      if (holds) return true;
      if (provably_unsafe(cell)) return false;
      if (!first) ++cursor_[base];  // the old witness input lost a successor
      return find_robust_witness(cell, evaluations);
    }
    bool pruning_tried = false;
    for (int k = 0; k < spec_.n_kappa; ++k) {
      if (!first && is_safe(witness_[base + k])) continue;
      if (!pruning_tried) {
        pruning_tried = true;
        if (provably_unsafe(cell)) return false;
      }
      if (!first) ++cursor_[base + k];
      if (!find_witness(cell, k, evaluations)) return false;
    }
    return true;
  }

  bool pass(const std::vector<std::int64_t>& live, bool first, std::int64_t& evaluations) {
    bool changed = false;
    std::int64_t evals = 0;
    refresh_row_extents();
    const std::int64_t count = static_cast<std::int64_t>(live.size());
#pragma omp parallel for schedule(dynamic, 256) reduction(|| : changed) reduction(+ : evals)
    for (std::int64_t i = 0; i < count; ++i) {
      const std::int64_t cell = live[i];
      if (!examine(cell, first, evals)) {
        remove(cell);
        changed = true;
      }
    }
    evaluations += evals;
    return changed;
  }

  const KernelSpec& spec_;
  std::vector<SpeedLayer> layers_;
  std::vector<std::uint8_t> safe_;
  std::vector<double> kappa_, sin_mu_, cos_mu_;
  std::vector<std::int32_t> witness_;
  std::vector<std::uint16_t> cursor_;
  std::vector<int> row_lo_, row_hi_;
};

}  // namespace

std::vector<std::uint8_t> constraint_set(const KernelSpec& spec) {
  std::vector<std::uint8_t> plane(static_cast<std::size_t>(spec.d.n) * spec.mu.n);
  for (int imu = 0; imu < spec.mu.n; ++imu)
    for (int id = 0; id < spec.d.n; ++id)
      plane[id + std::size_t(spec.d.n) * imu] = spec.in_constraint_set(spec.d.value(id), spec.mu.value(imu)) ? 1 : 0;
  std::vector<std::uint8_t> cells;
  cells.reserve(static_cast<std::size_t>(spec.cell_count()));
  for (int iv = 0; iv < spec.v.n; ++iv) cells.insert(cells.end(), plane.begin(), plane.end());
  return cells;
}

Kernel compute_kernel(const KernelSpec& spec, const KernelProgress& progress) {
  validate(spec);
  KernelSolver solver(spec);
  return solver.run(progress);
}

}  // namespace advroad
