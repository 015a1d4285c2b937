// dd-envelope, the braking-envelope terminal set of SPEC section 8.1: mu_{N+1} = 0,
// d_{N+1} in the Z_DD band of the narrowest lane ahead, v_{N+1} <= V(s_{N+1}) with V
// the smooth braking envelope (braking_envelope.hpp) of the road known so far, and
// s_{N+1} before the point where the car must have stopped. The backup manoeuvre
// behind it (steady-state steering, braking within U(v)) respects everything known
// ahead, so the set needs no smoothing filter and is never relaxed; a step without a
// solution is a solver failure or a model mismatch. No retry rule.
//
// The inner nodes after mpc.envelope.inner_from_s lie within V of the road's bends and
// limits too (inner_speed_bound), and those after mpc.envelope.inner_brake_from_s brake
// at most at f a_plan, which puts them within V of the stops as well (by the envelope's
// comparison argument backwards from x_{N+1}; the stops themselves stay with the
// x_{N+1} row). With x_{N+1} alone bound, a long horizon's optimum may run far above V
// in between: at 9 s it crosses a slalom of +-0.05 1/m at 10.8 m/s, cutting across the
// lane at the planning a_lat, where V (following the road at mu = 0) is 5.7 m/s, and
// it brakes for a stop with all of a_plan, above V. Such a plan is a safe plan of the
// kinematic model, but from its inner states the backup manoeuvre is not: when the
// plant's mismatch makes the next solve infeasible, the fallback has nothing sound to
// follow (falsifier, road space at 9 s: 15 of 222 evaluations left the road, by up to
// 6 cm; country road at 14 s: 164 fallback steps braking for the route's end;
// docs/falsify.md, docs/design/guarantee.md). With the bound from 2 s and the cap from
// 0.5 s, a plan may cut corners only within its first 2 s, as a 2 s plan does, and
// brake harder than the backup only within its first 0.5 s. The tightening
// keeps the recursion: old node k + 1 (within V, or old x_{N+1}) is new node k, the
// backup's step brakes within the cap, and V of a stretch does not fall as more road
// is known (a new stop, e.g. an obstacle, is not covered, as for x_{N+1}). The speed
// bound has no floor v_0 - b t_k (controller.cpp says why): a measured state above it
// leaves the first inner_brake_from_s seconds, which may brake with all of a_plan, to
// get back under it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "model/error.hpp"
#include "mpc/adaptive_kmax.hpp"
#include "mpc/braking_envelope.hpp"
#include "mpc/envelope_stop_piece.hpp"
#include "mpc/rest_progress_piece.hpp"
#include "mpc/terminal_set.hpp"
#include "safeset/discriminating_domain.hpp"

namespace advroad::mpc {
namespace {

// v_{N+1}^2 - V_s^2(s_{N+1}) <= 0 (the smooth envelope of V^2, see
// BrakingEnvelope::smooth_sq); without an envelope (before apply) the inactive row 0 in
// [-1, 1].
class EnvelopeRow final : public SmoothPiece<EnvelopeRow, 2, 1> {
 public:
  static constexpr bool kHasCost = false;
  static constexpr std::array<VarRef, 2> kVariables{{{0, kS}, {0, kV}}};
  static constexpr std::array<std::pair<int, int>, 3> kHessianEntries{{{0, 0}, {1, 0}, {1, 1}}};
  const char* name() const override { return "envelope-row"; }
  PieceKind kind() const override { return PieceKind::terminal; }
  void bounds(const PieceContext& ctx, int, double* lower, double* upper) const override {
    const bool on = ctx.data->envelope != nullptr;
    lower[0] = on ? -kInfBound : -1.0;
    upper[0] = on ? 0.0 : 1.0;
  }
  template <class T>
  std::array<T, 1> residuals_of(const PieceContext& ctx, int, const std::array<T, 2>& y) const {
    if (!ctx.data->envelope) {
      T zero = y[1] * 0.0;
      return {zero};
    }
    T row = y[1] * y[1] - ctx.data->envelope->smooth_sq(y[0]);
    return {row};
  }
};

// [m] beyond the horizon's reach plus the stopping distance at v_cap, the envelope
// ends (with a stop): on a road known far ahead (the whole road in the simulator) the
// grid stays a few hundred points, and a point that recedes with the car is as sound
// an end as s_known.
constexpr double kExtentMarginM = 50.0;

class EnvelopeTerminal final : public TerminalSet {
 public:
  static constexpr std::string_view kForm = "envelope";
  // x_{N+1} at rest (v_{N+1} = 0, s_{N+1} <= stop_by, d in the band; mu free, the
  // envelope row off): the car stays where it stopped, which is invariant whatever its
  // heading (SPEC 8.1's backup from rest). At rest mu cannot change, and asking
  // mu_{N+1} = 0 of a plan that starts at rest with the plant's small heading error
  // makes it creep forward to turn (measured: 45 to 133 Ipopt iterations per solve
  // behind a standing leader, and a fallback every few steps).
  static constexpr std::string_view kRestForm = "envelope-rest";
  // [m/s] a plan's terminal speed at or below this counts as rest.
  static constexpr double kRestSpeed = 1e-6;

  explicit EnvelopeTerminal(const TerminalSetup& setup) : setup_(setup) {
    const EnvelopeConfig& env = setup.config->envelope;
    // The first node strictly after inner_from_s (inner_from_s = 2 leaves a 2 s
    // horizon's N = 40 nodes untouched).
    if (env.inner_from_s > 0)
      inner_from_node_ = static_cast<int>(std::floor(env.inner_from_s / setup.config->ts + 1e-9)) + 1;
    if (env.inner_brake_from_s > 0)
      inner_brake_from_node_ = static_cast<int>(std::floor(env.inner_brake_from_s / setup.config->ts + 1e-9)) + 1;
    const double bound = dd_kmax_bound(setup.car, LaneWidths{1.25, 1.25});
    if (env.beyond_known == BeyondKnown::adversarial_road && env.kmax_unknown > bound)
      throw InputError("mpc.envelope.kmax_unknown = " + std::to_string(env.kmax_unknown) +
                       " is above the vehicle's steering-limit bound " + std::to_string(bound) + " 1/m");
  }

  std::vector<std::unique_ptr<OcpPiece>> constraint_pieces() const override {
    std::vector<std::unique_ptr<OcpPiece>> pieces;
    pieces.push_back(make_envelope_stop_piece());
    pieces.push_back(std::make_unique<EnvelopeRow>());
    pieces.push_back(make_rest_progress_piece());
    return pieces;
  }

  TerminalChoice choose(const TerminalContext& ctx) override {
    const MpcConfig& config = *setup_.config;
    const RoadView& road = *ctx.road;
    const double a_plan = setup_.plan_car.a_comb_max;
    const double factor = config.adaptive_kmax.stop_distance_factor;
    // Where the plan ends, and Algorithm 1's window from there: its narrowest lane
    // gives the band d_{N+1} (and the backup) keeps.
    const LookaheadWindow window =
        ctx.has_plan ? kmax_lookahead(ctx.plan_s, ctx.plan_v, a_plan, factor)
                     : kmax_lookahead_cold(ctx.measured.s, ctx.measured.v, config.horizon_s, a_plan,
                                           setup_.car.v_cap, factor);
    band_ = dd_offset_band(setup_.car, narrowest_lane(road, window, config.speed_limit_sample_step));
    const double d_max = std::max({0.0, -band_.lower, band_.upper});

    const double v_top = setup_.car.v_cap;
    const double extent = ctx.measured.s + v_top * config.horizon_s + v_top * v_top / (2.0 * a_plan) + kExtentMarginM;
    EnvelopeInput in;
    in.road = &road;
    in.s_begin = ctx.measured.s;
    in.s_known = std::min(road.settled_length(), extent);
    in.a_max = a_plan;
    in.d_max = d_max;
    in.v_bar = v_top;
    in.beyond = in.s_known < road.settled_length() ? BeyondKnown::stop : config.envelope.beyond_known;
    in.kmax_unknown = config.envelope.kmax_unknown;
    in.obstacles_s = ctx.obstacles_s;
    in.spacing = config.envelope.grid_spacing_m;
    in.brake_fraction = config.feasibility_brake_fraction;
    envelope_ = BrakingEnvelope::compute(in);
    // The stop line of the inner nodes only for a stop that is one: an obstacle, or the
    // end of a road that is known to its end. Not for the end of the stretch loaded so
    // far or of the extent, which recede with the car (the look-ahead is measured with
    // a_plan, the line with b < a_plan: it would bind at the top speed for nothing).
    stop_line_ = config.envelope.inner_stop_line && (envelope_.stop_by() < in.s_known || in.s_known >= road.length());
    // The previous plan ends at rest, where the envelope is 0 (its end then must be at
    // rest) or up to one grid spacing short of it: the rest set, which holds its
    // candidate (the backup holds it at rest; mu is frozen there, at whatever the plant
    // left it, and the moving set's mu_{N+1} = 0 may not hold). Further short of it
    // (the stop has moved on): the moving set first, the rest set as the retry.
    const bool plan_rests = ctx.has_plan && (ctx.plan_v <= kRestSpeed || ctx.plan_s >= envelope_.rest_from());
    const bool near_rest = ctx.plan_s >= envelope_.rest_from() - config.envelope.grid_spacing_m;
    retry_at_rest_ = plan_rests && !near_rest;
    TerminalChoice c;
    c.form = plan_rests && near_rest ? kRestForm : kForm;
    // The rest form bounds no inner node (inner_speed_bound), and a retry only goes
    // from the moving form to the rest form.
    if (c.form == kForm && inner_from_node_ <= config.horizon_steps()) {
      // The inner nodes' bound: the bends and limits of the road known, not its stops
      // (obstacles, the route's end, the end of the stretch loaded): the x_{N+1} row
      // holds those. Near a stop V falls steeply with s, and a bound evaluated at the
      // warm start's s_k was off by the step's change of s_k there (a 6 s horizon
      // braking for a road's end: 193 fallback steps in 700, Ipopt's iteration limit).
      EnvelopeInput bends = in;
      bends.obstacles_s = {};
      bends.beyond = BeyondKnown::open;
      bends_ = BrakingEnvelope::compute(bends);
    }
    c.kmax_ahead = road.max_abs_curvature(window.begin, window.end);
    c.v_bar = envelope_.smooth(window.begin);
    return c;
  }

  void apply(const TerminalChoice& choice, SolveData& data) const override {
    const bool at_rest = choice.form == kRestForm;
    data.envelope = at_rest ? nullptr : &envelope_;
    if (at_rest) {
      data.terminal_lower[kV] = data.terminal_upper[kV] = 0.0;
      data.rest_progress_penalty = setup_.config->envelope.rest_progress_penalty;
    } else {
      data.terminal_lower[kMu] = data.terminal_upper[kMu] = 0.0;
    }
    data.terminal_lower[kD] = std::min(0.0, band_.lower);
    data.terminal_upper[kD] = std::max(0.0, band_.upper);
    data.terminal_upper[kS] = std::min(data.terminal_upper[kS], envelope_.stop_by());
    data.brake_cap = brake_cap(choice);
    if (!at_rest && stop_line_ && std::isfinite(envelope_.stop_by())) {
      data.stop_line_s = envelope_.stop_by();
      data.stop_line_brake = straight_brake();
    }
  }

  // The moving set's inputs from inner_brake_from_s on brake at most as V does,
  // f a_plan; the rest set's are free (the car is stopping where it is).
  BrakeCap brake_cap(const TerminalChoice& choice) const override {
    if (choice.form == kRestForm || inner_brake_from_node_ > setup_.config->horizon_steps()) return {};
    return {inner_brake_from_node_, straight_brake()};
  }

  // Stopped short of the envelope's 0 (the limit has moved on): the moving set first,
  // then the rest set, which holds the previous plan's candidate.
  std::optional<TerminalChoice> retry(const TerminalChoice& failed) const override {
    if (!retry_at_rest_ || failed.form != kForm) return std::nullopt;
    TerminalChoice rest = failed;
    rest.form = kRestForm;
    return rest;
  }

  double speed_bound(const TerminalChoice& choice, double, const LaneWidths&) const override { return choice.v_bar; }
  double inner_speed_bound(const TerminalChoice& choice, int node, double s) const override {
    if (node < inner_from_node_ || choice.form != kForm) return std::numeric_limits<double>::infinity();
    return bends_.smooth(s);
  }
  double speed_bound_at(const TerminalChoice&, double s, double, const LaneWidths&) const override {
    return envelope_.smooth(s);
  }

 private:
  // V's braking on a straight, f a_plan: the stop line's and the cap's rate.
  double straight_brake() const {
    return envelope_backup_brake(0.0, setup_.plan_car.a_comb_max, setup_.config->feasibility_brake_fraction);
  }

  TerminalSetup setup_;
  BrakingEnvelope envelope_;
  BrakingEnvelope bends_;  // V of the road's bends and limits alone (inner_speed_bound)
  bool retry_at_rest_ = false;
  bool stop_line_ = false;  // the inner nodes' stop line is on (envelope_stop_piece.hpp)
  int inner_from_node_ = std::numeric_limits<int>::max();  // first node within V (inner_speed_bound)
  int inner_brake_from_node_ = std::numeric_limits<int>::max();  // first input the cap bounds
  OffsetBand band_;  // Z_DD's band of the narrowest lane in the window ahead of the plan's end
};

}  // namespace

std::unique_ptr<TerminalSet> make_dd_envelope_terminal(const TerminalSetup& setup) {
  return std::make_unique<EnvelopeTerminal>(setup);
}

}  // namespace advroad::mpc
