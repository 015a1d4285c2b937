#pragma once
// The gridded discriminating-kernel problem (SPEC section 4): axes, adversary and
// input grids, and the exact semantics every kernel algorithm must share
// (grid values, input admissibility, projection of a successor to the grid, K^0).
#include <cmath>
#include <cstdint>
#include <string>

#include "model/curvilinear.hpp"
#include "model/road_constraint.hpp"
#include "model/vehicle.hpp"

namespace advroad {

// n equally spaced values start + i * step, step = (end - start) / (n - 1), evaluated
// in exactly that order (SPEC section 4: part of the reference data's contract; with
// start = -end or start = 0 the step is the reference's 2*end/(n - 1) or end/(n - 1)).
struct Axis {
  double start = 0.0;
  double end = 1.0;
  int n = 2;

  double value(int i) const { return start + i * step(); }
  double step() const { return (end - start) / (n - 1); }
  // Nearest grid index of x, round((x - start) / step), or -1 when that falls
  // outside [0, n-1] (or x is NaN).
  int nearest(double x) const {
    const double t = (x - start) / step();
    if (!(t > -0.5 && t < n - 0.5)) return -1;
    const int i = static_cast<int>(std::round(t));
    return (i >= 0 && i < n) ? i : -1;
  }
};

// Which player commits first.
enum class Game {
  disc,    // the road picks kappa, then the controller answers (discriminating kernel)
  robust,  // the controller picks u before seeing kappa (robust control-invariant set)
};
const char* game_name(Game g);
Game parse_game(const std::string& name);  // throws InputError

struct KernelSpec {
  VehicleParams car;
  LaneWidths lane;      // the kernel grid of the paper uses 1.25 m each side
  double kappa_max = 0.1;
  Axis d, mu, v;
  int n_kappa = 5;      // adversary grid linspace(-kmax, kmax)
  int n_delta = 9;      // linspace(-dbar(v), dbar(v))
  int n_accel = 9;      // linspace(accel_min, accel_max)
  double ts = 0.2;      // one RK4 step
  Game game = Game::disc;

  std::int64_t cell_count() const { return std::int64_t(d.n) * mu.n * v.n; }
  std::int64_t index(int id, int imu, int iv) const { return id + std::int64_t(d.n) * (imu + std::int64_t(mu.n) * iv); }
  Axis kappa_axis() const { return {-kappa_max, kappa_max, n_kappa}; }
  Axis accel_axis() const { return {car.accel_min, car.accel_max, n_accel}; }
  // Steering range at speed v: min(delta_max, atan(a_max L / v^2)) (atan(+inf) at v = 0).
  double steer_limit(double v) const { return std::min(car.delta_max, std::atan(car.a_comb_max * car.wheelbase / (v * v))); }
  Axis delta_axis(double v) const {
    const double limit = steer_limit(v);
    return {-limit, limit, n_delta};
  }
  // (v^2 tan(delta) / L)^2 + a^2 <= a_max^2.
  bool admissible(double v, double delta, double a) const {
    const double lat = lateral_accel(v, delta, car.wheelbase);
    return lat * lat + a * a <= car.a_comb_max * car.a_comb_max;
  }
  // Grid cell of the successor g(z, u, kappa) (one RK4 step, each coordinate rounded
  // to the nearest index), or -1 when it leaves the grid. The plain formula.
  std::int64_t successor_cell(const ReducedState<double>& z, double delta, double a, double kappa) const {
    const ReducedState<double> next = rk4_step(z, Input<double>{delta, a}, kappa, car.wheelbase, ts);
    const int id = d.nearest(next.d), imu = mu.nearest(next.mu), iv = v.nearest(next.v);
    if (id < 0 || imu < 0 || iv < 0) return -1;
    return index(id, imu, iv);
  }
  ReducedState<double> cell_state(std::int64_t cell) const {
    const int id = static_cast<int>(cell % d.n);
    const int imu = static_cast<int>((cell / d.n) % mu.n);
    const int iv = static_cast<int>(cell / (std::int64_t(d.n) * mu.n));
    return {d.value(id), mu.value(imu), v.value(iv)};
  }
  // K^0: the whole car inside the lane (independent of v), in the reference's form
  // c <= W - tight && c >= -W + tight (l_r = L/2 = 1.34, L_c/2 = 2.26, W_c/2 = 0.9085
  // are exact halves in binary, so the vehicle's parameters give the same doubles).
  bool in_constraint_set(double d_value, double mu_value) const {
    const double tight = car.half_length() * std::sin(std::fabs(mu_value)) + car.half_width() * std::cos(mu_value);
    const double centre = d_value + car.rear_to_centre * std::sin(mu_value);
    return centre <= lane.left - tight && centre >= -lane.right + tight;
  }
};

// The paper's grid for kmax: d over the lane less the car's half-width, mu over
// [-mu_max, mu_max], v over [0, min(sqrt(a_max / kmax), v_cap)].
KernelSpec paper_spec(const VehicleParams& car, const LaneWidths& lane, double kappa_max, int nd = 101, int nmu = 81,
                      int nv = 135);

// Cells a kernel may have (2^30, 120 times the paper's test grid): one byte each,
// and the solver keeps more per cell.
constexpr std::int64_t kMaxKernelCells = std::int64_t{1} << 30;

// Throws InputError naming the value when the spec cannot be computed: kmax <= 0 or
// beyond the steering bound, an axis with fewer than 2 points, more than
// kMaxKernelCells cells, a lane narrower than the car, a non-positive sampling time.
void validate(const KernelSpec& spec);

}  // namespace advroad
