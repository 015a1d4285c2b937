#pragma once
// Terminal sets (SPEC sections 3 and 5) as registered classes. Each holds, for its
// variant: the constraint pieces its NLP has at x_{N+1} (terminal_pieces.hpp), the
// bounds and parameters it puts on them per solve, the speed bound the warm start
// respects, its kmax policy (which set the next solve uses) and its retry rule (which
// set to try after a failed solve). The registry, keyed by the CLI name, replaces the
// variant switches: adding a terminal set is one file and one registration (see
// docs/extending.md).
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mpc/mpc_config.hpp"
#include "mpc/ocp_piece.hpp"
#include "mpc/solve_data.hpp"
#include "mpc/terminal_function.hpp"

namespace advroad::mpc {

// The terminal set of one solve.
struct TerminalChoice {
  // The constraint form (a string literal of the terminal set: "none", "zdd", ...).
  // A change of form changes which variables are fixed: Ipopt rebuilds its structure
  // and duals do not carry over.
  std::string_view form = "none";
  double kmax = 0.0;  // the form's curvature parameter
  double kmax_ahead = 0.0, kmax_used = 0.0, v_bar = 0.0;
  bool capped = false;   // kmax or v_bar relaxed to what the horizon can reach
  bool network = false;  // the form is the network's set (MpcStepResult::terminal_network)
  // nndk-adaptive with network == false: why Z_DD (MpcStepResult::terminal_fallback_reason).
  NetworkFallback network_fallback = NetworkFallback::none;
};

// What a kmax policy reads.
struct TerminalContext {
  PathState<double> measured{0, 0, 0, 0};
  const RoadView* road = nullptr;
  // The previous accepted plan: its terminal state (s, v) and its age in steps.
  bool has_plan = false;
  double plan_s = 0.0, plan_v = 0.0;
  int plan_age = 0;
  // Points on the road (arc length) the car must stop before (SPEC 8.2).
  std::span<const double> obstacles_s{};
};

// What a terminal set is built from.
struct TerminalSetup {
  const MpcConfig* config = nullptr;
  VehicleParams car;       // the car
  VehicleParams plan_car;  // the car at the planning margin (a_comb_max reduced)
  std::shared_ptr<const SmoothTerminalFunction> network;  // null unless needs_network
};

class TerminalSet {
 public:
  virtual ~TerminalSet() = default;
  // The constraint pieces at x_{N+1}, once per NLP (rows in every solve: a form that
  // does not use them leaves them inactive).
  virtual std::vector<std::unique_ptr<OcpPiece>> constraint_pieces() const { return {}; }
  // The kmax policy: the set of the next solve (may keep state, e.g. a KmaxFilter).
  virtual TerminalChoice choose(const TerminalContext& ctx) = 0;
  // Writes the choice into the NLP's data: its pieces' parameters and the bounds on
  // x_{N+1} (SolveData::terminal_lower/upper).
  virtual void apply(const TerminalChoice& choice, SolveData& data) const = 0;
  // Upper bound the set puts on v_{N+1} at offset d (infinite if none).
  virtual double speed_bound(const TerminalChoice& choice, double d, const LaneWidths& lane) const;
  // The same at arc length s, for sets whose bound depends on s (dd-envelope).
  virtual double speed_bound_at(const TerminalChoice& choice, double /*s*/, double d, const LaneWidths& lane) const {
    return speed_bound(choice, d, lane);
  }
  // Upper bound the set puts on v_k at an inner node k (1..N) at arc length s, a
  // tightening along the horizon (infinite if none): the controller takes it into the
  // node's speed bound like a speed limit, at the warm start's s_k.
  virtual double inner_speed_bound(const TerminalChoice& /*choice*/, int /*node*/, double /*s*/) const {
    return std::numeric_limits<double>::infinity();
  }
  // The cap the set puts on the braking of the inner inputs (none by default): apply()
  // writes it into SolveData::brake_cap; the previous plan's candidate and the fallback
  // brake within it too.
  virtual BrakeCap brake_cap(const TerminalChoice& /*choice*/) const { return {}; }
  // The retry rule: the set to solve the same step with after `failed` did not converge.
  virtual std::optional<TerminalChoice> retry(const TerminalChoice& /*failed*/) const { return std::nullopt; }
  // Forgets the history (kmax filter).
  virtual void reset() {}
};

using TerminalFactory = std::function<std::unique_ptr<TerminalSet>(const TerminalSetup&)>;

// Registers a terminal set under `name` (replacing one of that name). needs_network:
// the controller loads config.nndk.network_file when it is not given a network.
void register_terminal_set(const std::string& name, TerminalFactory factory, bool needs_network = false);
// Names in registration order (the five of SPEC section 3 first).
std::vector<std::string> registered_terminal_sets();
// The registry's copy of the name (stable storage), or null if not registered.
const std::string* find_terminal_set(std::string_view name);
bool terminal_set_needs_network(std::string_view name);
// InputError listing the valid names if `name` is not registered.
std::unique_ptr<TerminalSet> make_terminal_set(std::string_view name, const TerminalSetup& setup);

// The built-in sets (terminal_sets.cpp), registered on first use of the registry.
std::unique_ptr<TerminalSet> make_no_terminal(const TerminalSetup& setup);
std::unique_ptr<TerminalSet> make_zero_velocity_terminal(const TerminalSetup& setup);
std::unique_ptr<TerminalSet> make_dd_fixed_terminal(const TerminalSetup& setup);
std::unique_ptr<TerminalSet> make_dd_adaptive_terminal(const TerminalSetup& setup);
std::unique_ptr<TerminalSet> make_nndk_adaptive_terminal(const TerminalSetup& setup);
std::unique_ptr<TerminalSet> make_dd_envelope_terminal(const TerminalSetup& setup);

}  // namespace advroad::mpc
