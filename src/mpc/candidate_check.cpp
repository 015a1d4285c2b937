#include "mpc/candidate_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "mpc/admissible.hpp"
#include "mpc/stage_pieces.hpp"

namespace advroad::mpc {
namespace {

// The fixed-point iteration of the trapezoid contracts by about ts/2 times the model's
// Lipschitz constant (< 0.1 at the car's speeds): a few iterations reach round-off.
constexpr int kMaxTrapezoidIterations = 50;
constexpr double kTrapezoidConvergence = 1e-13;
// The backup step: each iteration moves x+ only through d+, s+ and v+ (terms of order
// ts^2 in the steering), so a few iterations reach round-off.
constexpr int kBackupIterations = 6;

PathState<double> add(const PathState<double>& x, const PathState<double>& a, const PathState<double>& b, double h) {
  return {x.s + h * (a.s + b.s), x.d + h * (a.d + b.d), x.mu + h * (a.mu + b.mu), x.v + h * (a.v + b.v)};
}

double largest_change(const PathState<double>& a, const PathState<double>& b) {
  return std::max({std::abs(a.s - b.s), std::abs(a.d - b.d), std::abs(a.mu - b.mu), std::abs(a.v - b.v)});
}

constexpr const char* kVariableNames[] = {"s", "d", "mu", "v", "delta", "a"};

// The group of a row of the full layout; the detail is its piece.
std::pair<std::string_view, std::string_view> row_group_of(const PathFollowingNlp& nlp, int row) {
  const PathFollowingNlp::RowOwner owner = nlp.row_owner(row);
  if (owner.piece < 0) return {"other", ""};
  const OcpPiece& piece = nlp.piece(owner.piece);
  const std::string_view name = piece.name();
  if (piece.kind() == PieceKind::terminal) return {"terminal", name};
  if (name == "trapezoid-dynamics") return {"dynamics", name};
  if (name == "combined-acceleration") return {"input", name};
  if (std::string_view(piece.row_group()) == kRoadGroup) return {"road", name};
  return {"other", name};
}

// The group of a violated bound on variable `index`; `below`: its lower bound; the
// detail is the variable's name. At x_{N+1} a bound the terminal set put there
// (tighter than the node's own) is the terminal set's.
std::pair<std::string_view, std::string_view> bound_group_of(const OcpLayout& layout, const SolveData& data, int index,
                                                             double value, bool below, double tolerance) {
  const int node = index / OcpLayout::kNodeVars, local = index % OcpLayout::kNodeVars;
  const std::string_view name = kVariableNames[local];
  if (node == layout.N + 1) {
    const bool terminal = below ? value < data.terminal_lower[local] - tolerance : value > data.terminal_upper[local] + tolerance;
    if (terminal || local == kS) return {"terminal", name};
  }
  switch (local) {
    case kD: return {"road", name};
    case kMu: return {"heading", name};
    case kV: return {"speed", name};
    case kDelta:
    case kA: return {"input", name};
    default: return {"other", name};
  }
}

}  // namespace

PathState<double> trapezoid_step(const PathState<double>& x, const Input<double>& u, const RoadView& road,
                                 double wheelbase, double ts) {
  const PathState<double> rate_here = path_rate(x, u, road.curvature(x.s).kappa, wheelbase);
  PathState<double> next = add(x, rate_here, PathState<double>{0, 0, 0, 0}, ts);  // explicit Euler to start
  for (int i = 0; i < kMaxTrapezoidIterations; ++i) {
    const PathState<double> rate_next = path_rate(next, u, road.curvature(next.s).kappa, wheelbase);
    const PathState<double> better = add(x, rate_here, rate_next, ts / 2.0);
    const double change = largest_change(better, next);
    next = better;
    if (change < kTrapezoidConvergence) break;
  }
  return next;
}

BackupStep backup_step(const PathState<double>& x, const RoadView& road, const VehicleParams& accel_car, double ts,
                       double max_brake) {
  const double L = accel_car.wheelbase, h = ts / 2.0;
  const double kappa = road.curvature(x.s).kappa;
  const double turn_here = kappa * x.v * std::cos(x.mu) / (1.0 - x.d * kappa);  // the path's heading rate at x
  // Start from the continuous manoeuvre's steady-state steering, then steer so that
  // the trapezoid lands on mu = 0 at the next node:
  //   0 = mu + h ((v + v+) tan(delta) / L - turn(x) - turn(x+)),
  // x+ from the previous iterate (it depends on delta only through d+, s+ and the
  // braking U(v) leaves).
  BackupStep step;
  double tan_delta = kappa * L / (1.0 - x.d * kappa);
  for (int i = 0; i < kBackupIterations; ++i) {
    step.input = project_to_admissible({std::atan(tan_delta), -std::min(accel_car.a_comb_max, max_brake)}, x.v, accel_car);
    step.input.a = std::max(step.input.a, -std::max(0.0, x.v) / ts);  // brake to a standstill, not beyond
    step.next = trapezoid_step(x, step.input, road, L, ts);
    const double v_sum = x.v + step.next.v;
    if (!(v_sum > 0.0)) break;  // standing: the heading does not change
    const double kappa_next = road.curvature(step.next.s).kappa;
    const double turn_next = kappa_next * step.next.v * std::cos(step.next.mu) / (1.0 - step.next.d * kappa_next);
    tan_delta = L * (turn_here + turn_next - x.mu / h) / v_sum;
  }
  return step;
}

void build_candidate(const Plan& plan, const FallbackPolicy& fallback, const OcpLayout& layout,
                     const PathState<double>& measured, const RoadView& road, const VehicleParams& accel_car,
                     double ts, std::vector<double>& x, const BrakeCap& brake_cap) {
  const int N = layout.N;
  const int first = plan.age + 1;  // the plan's node that becomes node 0
  MpcStepResult shifted;
  fallback.copy_plan(plan.point.x, first, shifted);
  const int plan_inputs = static_cast<int>(shifted.plan_inputs.size());  // u_first .. u_N
  x.assign(layout.num_vars(), 0.0);
  PathState<double> state = measured;
  for (int k = 0; k <= N + 1; ++k) {
    const int b = layout.var(k, 0);
    x[b + kS] = state.s;
    x[b + kD] = state.d;
    x[b + kMu] = state.mu;
    x[b + kV] = state.v;
    if (k > N) break;
    Input<double> u;
    if (k < plan_inputs) {
      u = shifted.plan_inputs[k];
      state = trapezoid_step(state, u, road, accel_car.wheelbase, ts);
    } else {
      const BackupStep backup = backup_step(state, road, accel_car, ts, brake_cap.max_brake(k));
      u = backup.input;
      state = backup.next;
    }
    x[b + kDelta] = u.delta;
    x[b + kA] = u.a;
  }
}

CandidateVerdict check_candidate(PathFollowingNlp& nlp, const std::vector<double>& x, double tolerance) {
  const OcpLayout& layout = nlp.layout();
  const int n = layout.num_vars(), m = layout.num_rows();
  std::vector<double> x_l(n), x_u(n), g_l(m), g_u(m), g(m);
  nlp.bounds(x_l.data(), x_u.data(), g_l.data(), g_u.data());
  nlp.full_constraints(x.data(), g.data());
  CandidateVerdict verdict;
  verdict.checked = true;
  int worst_var = -1, worst_row = -1;
  bool worst_below = false;
  auto consider = [&](double amount, int var, int row, bool below) {
    if (!std::isfinite(amount)) amount = std::numeric_limits<double>::infinity();
    if (!(amount > verdict.violation)) return;
    verdict.violation = amount;
    worst_var = var;
    worst_row = row;
    worst_below = below;
  };
  for (int i = 0; i < n; ++i) {
    consider(x_l[i] - x[i], i, -1, true);
    consider(x[i] - x_u[i], i, -1, false);
  }
  for (int j = 0; j < m; ++j) {
    consider(g_l[j] - g[j], -1, j, true);
    consider(g[j] - g_u[j], -1, j, false);
  }
  if (verdict.violation <= tolerance) return verdict;
  std::tie(verdict.group, verdict.detail) =
      worst_row >= 0 ? row_group_of(nlp, worst_row)
                     : bound_group_of(layout, nlp.data(), worst_var, x[worst_var], worst_below, tolerance);
  return verdict;
}

}  // namespace advroad::mpc
