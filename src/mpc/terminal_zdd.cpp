#include "mpc/terminal_zdd.hpp"

#include <algorithm>
#include <cmath>

#include "mpc/terminal_pieces.hpp"
#include "safeset/discriminating_domain.hpp"

namespace advroad::mpc {

ZddTerminal::ZddTerminal(const TerminalSetup& setup, bool whole_road)
    : setup_(setup), whole_road_(whole_road), kmax_filter_(setup.config->adaptive_kmax) {}

std::vector<std::unique_ptr<OcpPiece>> ZddTerminal::constraint_pieces() const {
  std::vector<std::unique_ptr<OcpPiece>> pieces;
  pieces.push_back(make_zdd_speed_rows_piece());
  return pieces;
}

TerminalChoice ZddTerminal::zdd_choice(const TerminalContext& ctx) {
  const MpcConfig& config = *setup_.config;
  const RoadView& road = *ctx.road;
  const double a_plan = setup_.plan_car.a_comb_max;
  TerminalChoice c;
  c.v_bar = setup_.car.v_cap;
  // Algorithm 1's window, from the previous solution's terminal state.
  window_ = ctx.has_plan ? kmax_lookahead(ctx.plan_s, ctx.plan_v, a_plan, config.adaptive_kmax.stop_distance_factor)
                         : kmax_lookahead_cold(ctx.measured.s, ctx.measured.v, config.horizon_s, a_plan,
                                               setup_.car.v_cap, config.adaptive_kmax.stop_distance_factor);
  const LookaheadWindow& window = window_;
  if (whole_road_) {
    c.kmax_ahead = c.kmax_used = road.max_abs_curvature(0.0, road.length());
  } else {
    c.kmax_ahead = road.max_abs_curvature(window.begin, window.end);
    c.kmax_used = kmax_filter_.update(c.kmax_ahead);
  }
  if (config.terminal_speed_from_limits)
    c.v_bar = std::min(setup_.car.v_cap, min_speed_limit(road, window, config.speed_limit_sample_step));
  relax_terminal_speed(c, ctx);
  c.form = kForm;
  c.kmax = c.kmax_used;
  return c;
}

// Reachability. The terminal speed bound V_T = min(v_bar, sqrt(a_max / kmax)) may
// drop faster than the car can follow: a bend or a lower limit enters the look-ahead
// window at speed (one-sided kmax rises at once). Below what the previous plan, shifted
// and braked at b in its new last stage, reaches, the NLP may be infeasible and
// control would pass to the fallback, which keeps driving the old plan. So the
// terminal bound falls by at most b ts per step (b = feasibility_brake_fraction *
// a_max): max(V_T, v_T,prev - b ts). The plan cannot postpone the braking: its
// terminal speed must fall every step. Without a plan: v_0 - b T. kmax_used / v_bar
// report the relaxed set.
void ZddTerminal::relax_terminal_speed(TerminalChoice& c, const TerminalContext& ctx) const {
  const MpcConfig& config = *setup_.config;
  const double a_plan = setup_.plan_car.a_comb_max;
  const double brake = config.feasibility_brake_fraction * a_plan;
  const double reachable = ctx.has_plan ? ctx.plan_v - brake * config.ts * (ctx.plan_age + 1)
                                        : ctx.measured.v - brake * config.horizon_s;
  const double true_bound = c.kmax_used > 0.0 ? std::min(c.v_bar, std::sqrt(a_plan / c.kmax_used)) : c.v_bar;
  if (reachable <= 0.0 || true_bound >= reachable) return;
  c.capped = true;
  c.v_bar = std::max(c.v_bar, reachable);
  if (c.kmax_used * reachable * reachable > a_plan) c.kmax_used = a_plan / (reachable * reachable);
}

void ZddTerminal::apply_zdd(const TerminalChoice& choice, SolveData& data) const {
  const OffsetBand band = dd_offset_band(setup_.car, data.lanes.back());
  data.zdd_kmax = choice.kmax;
  data.terminal_lower[kMu] = data.terminal_upper[kMu] = 0.0;
  data.terminal_lower[kD] = band.lower;
  data.terminal_upper[kD] = band.upper;
  data.terminal_upper[kV] = std::max(0.0, choice.v_bar);
}

double ZddTerminal::speed_bound(const TerminalChoice& choice, double d, const LaneWidths& lane) const {
  return DiscriminatingDomain{setup_.plan_car, lane, choice.kmax, choice.v_bar}.speed_bound(d);
}

std::unique_ptr<TerminalSet> make_dd_fixed_terminal(const TerminalSetup& setup) {
  return std::make_unique<ZddTerminal>(setup, true);
}
std::unique_ptr<TerminalSet> make_dd_adaptive_terminal(const TerminalSetup& setup) {
  return std::make_unique<ZddTerminal>(setup, false);
}

}  // namespace advroad::mpc
