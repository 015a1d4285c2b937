#pragma once
// Configuration of the path-following MPC (SPEC section 3 and 5). Every number has a
// documented default here and in config/mpc.yaml; load_mpc_config is strict (unknown
// keys and unknown Ipopt options are errors).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/vehicle.hpp"

namespace advroad {

// Terminal constraint on x_{N+1} (SPEC section 3 table): the name of a registered
// terminal set (mpc/terminal_set.hpp). The five of the table are named here; a set
// registered elsewhere is reached through parse_terminal.
struct TerminalVariant {
  std::string_view name;  // a literal or the registry's copy: never dangling

  static const TerminalVariant none, zero_velocity, dd_fixed, dd_adaptive, nndk_adaptive;
  friend bool operator==(const TerminalVariant& a, const TerminalVariant& b) { return a.name == b.name; }
};
inline constexpr TerminalVariant TerminalVariant::none{"none"};
inline constexpr TerminalVariant TerminalVariant::zero_velocity{"zero-velocity"};
inline constexpr TerminalVariant TerminalVariant::dd_fixed{"dd-fixed"};
inline constexpr TerminalVariant TerminalVariant::dd_adaptive{"dd-adaptive"};
inline constexpr TerminalVariant TerminalVariant::nndk_adaptive{"nndk-adaptive"};

// A registered name ("none", "zero-velocity", "dd-fixed", "dd-adaptive",
// "nndk-adaptive", ...); InputError listing the valid names otherwise.
TerminalVariant parse_terminal(const std::string& name);
std::string terminal_name(TerminalVariant variant);
std::vector<std::string> terminal_names();  // the registered names

// The linear solver of Ipopt's KKT systems. ldlt: advroad's sparse LDL^T
// (mpc/sparse_ldlt.hpp, bound into Ipopt as mpc/ipopt_interposition.hpp describes;
// MUMPS when that binding is not in effect). mumps: Ipopt's MUMPS.
enum class LinearSolver { ldlt, mumps };

// "ldlt", "mumps"; InputError naming the valid names otherwise.
LinearSolver parse_linear_solver(const std::string& name);
std::string linear_solver_name(LinearSolver solver);

// Stage cost q_d d^2 + q_mu mu^2 + q_lat a_lat^2 + q_long a^2 + q_ddelta ddelta^2
// + q_da da^2, terminal cost q_d_terminal d^2 + q_mu_terminal mu^2 - q_progress s_{N+1}.
struct MpcWeights {
  double q_d = 10.0;
  double q_mu = 10.0;
  double q_lat = 0.01;
  double q_long = 0.01;
  double q_ddelta = 500.0;
  double q_da = 2.0;
  double q_progress = 10.0;
  double q_d_terminal = 100.0;
  double q_mu_terminal = 100.0;
};

// How kmax_t follows the true maximum ahead (SPEC section 5).
//  one_sided: kmax_t = max(kmax, (1 - lambda) kmax_{t-1} + lambda kmax): rises at once,
//             decays with lambda (never below the maximum ahead: conservative).
//  paper:     kmax_t = (1 - lambda) kmax_{t-1} + lambda kmax (Algorithm 1 as printed).
enum class KmaxSmoothing { one_sided, paper };

struct AdaptiveKmaxConfig {
  double lambda = 0.02;
  double stop_distance_factor = 1.5;  // look-ahead = factor * stopping distance
  KmaxSmoothing smoothing = KmaxSmoothing::one_sided;
  // The kmax handed to the NLP follows the smoothed value up at once but down only in
  // steps of this relative size: a terminal set that moves every step costs Ipopt
  // iterations every step (measured: 4-5 instead of 1-2 while decaying).
  double decay_quantum = 0.05;
};

// The network's kmax range and cut-off are read from its model file (NndkTerminal).
struct NndkConfig {
  std::string network_file;  // model file (safeset/nn_kernel format); empty: nndk-adaptive
                             // is refused with InputError
};

// What the braking envelope (dd-envelope, SPEC section 8.1) assumes beyond the road
// known so far (s_known).
//  stop:             the car must be able to stop before s_known, V(s_known) = 0 (sound
//                    against anything, and it covers the route's end).
//  adversarial_road: the paper's assumption: |kappa| <= kmax_unknown, no obstacle and
//                    no lower speed limit beyond s_known, V(s_known) =
//                    sqrt(a_max (1 - d_max kmax_unknown) / kmax_unknown). Sound only
//                    under that assumption.
//  open:             nothing beyond s_known binds: V(s_known) is the cap of the last
//                    interval known (the inner nodes' bound of the bends and limits,
//                    mpc/terminal_envelope.cpp). Not a configuration value: sound for
//                    no terminal state on its own.
enum class BeyondKnown { stop, adversarial_road, open };

struct EnvelopeConfig {
  BeyondKnown beyond_known = BeyondKnown::stop;
  // [1/m] the road class's curvature bound beyond s_known (adversarial_road); at most
  // the steering-limit bound tan(delta_max) / (L + d_max tan(delta_max)) (SPEC 4).
  double kmax_unknown = 0.2;
  double grid_spacing_m = 1.0;  // [m] grid of the backward pass, in (0, 1]
  // Every inner node within braking at f a_plan of the road's end or an obstacle, not
  // only x_{N+1} within V (mpc/envelope_stop_piece.hpp). Off: on the country road at
  // 9 s it kept the car inside the envelope but Ipopt failed more often
  // (docs/design/guarantee.md).
  bool inner_stop_line = false;
  // [s] every node of the moving set's plan later than this along the horizon lies
  // within V of the bends and limits as well, not only x_{N+1} (the node's speed bound,
  // at the warm start's s_k): from anywhere on the plan after that time (and
  // inner_brake_from_s) the backup manoeuvre is a safe continuation, so a failed solve
  // there has one (mpc/terminal_envelope.cpp). 0: off; at horizons up to it, x_{N+1}
  // alone.
  double inner_from_s = 2.0;
  // [s] from the first node later than this along the horizon, the plan brakes at most
  // at the envelope's rate on a straight, f a_plan (a box bound on a_k): with x_{N+1}
  // within V the nodes before it then lie within V of the stops too, by the envelope's
  // comparison argument, and the first inner_brake_from_s seconds keep U(v)'s rest to
  // absorb the plant's mismatch. 0: off.
  double inner_brake_from_s = 0.5;
  // [1/m] per node: w sum_{k=1..N+1} s_k added to the cost while the rest set is the
  // terminal set (mpc/rest_progress_piece.hpp), so that v_k >= 0 at the plan's resting
  // nodes has a clear multiplier; a cost term only (the feasible set is unchanged).
  // 0: off. On the leader roads of `advroad stress --leader` 0.05 takes the fallbacks
  // on the approach to a stop from 10 to 0, but at a road's end the car then comes to
  // rest 1 to 5 m short of it (docs/design/tried.md).
  double rest_progress_penalty = 0.0;
};

// The backup manoeuvre's feedback law (mpc/backup_tracker.hpp), applied at every step
// without an accepted solve: the lateral error d - d_b follows a second-order response
// of this natural frequency and damping (speed-scheduled gains, held below min_speed).
struct BackupConfig {
  // [rad/s] in (0, 0.2 / ts]: slow against the tyres' lateral modes (about 10 1/s at
  // 20 m/s), resolved by the control period (30 samples per period at the bound).
  double natural_frequency = 1.5;
  double damping = 1.0;   // in [0.3, 3]
  double min_speed = 2.0; // [m/s] > 0: the gains' speed is held at or above it
};

struct MpcConfig {
  double horizon_s = 2.0;  // N = horizon_s / ts
  double ts = 0.05;
  TerminalVariant terminal = TerminalVariant::dd_adaptive;
  MpcWeights weights;
  AdaptiveKmaxConfig adaptive_kmax;
  // v_bar of Z_DD = min(v_cap, speed limits over the look-ahead window) when true,
  // v_cap alone when false.
  bool terminal_speed_from_limits = true;
  double speed_limit_sample_step = 1.0;  // [m] sampling of the (piecewise-constant) limit
  NndkConfig nndk;
  EnvelopeConfig envelope;
  // Deceleration b = fraction * a_max the horizon is assumed able to brake with: speed
  // bounds (speed limits per node, the terminal set's v_bar and kmax) are never set
  // below v_0 - b t, so that a curve or a lower limit entering the look-ahead keeps
  // the NLP feasible and the MPC brakes instead of falling back.
  double feasibility_brake_fraction = 0.8;
  // The NLP plans with U(v) and Z_DD's speed bound at this fraction of a_max; a solve
  // that fails is repeated once with the full a_max before the fallback takes over.
  // Z_DD of a smaller a_max is still a discriminating domain (it is the one of the
  // smaller input set), so the guarantee stands; the margin absorbs the mismatch
  // between the kinematic model and the plant, which otherwise leaves a plan that
  // rides U(v)'s boundary infeasible at the next step (Ipopt then fails for tens of
  // steps entering a bend at the terminal set's speed).
  double planning_accel_fraction = 0.9;
  // A full-a_max solve (the car is outside the margin) bounds each node's speed by
  // max(margin curve speed sqrt(a_margin / |kappa(s_k)|), v_0 - b_r t_k), b_r = this
  // fraction of a_max: its plan brakes back inside the margin instead of postponing
  // the braking to the horizon's end, step after step.
  double recovery_brake_fraction = 0.2;
  // Up to this horizon the warm start inserts its new stage before the plan's final
  // braking phase (which the terminal set shapes) instead of appending it at the end;
  // longer horizons end on road-driven braking and do better with the plain shift.
  double warm_start_insertion_max_horizon_s = 4.0;
  // Ipopt's initial barrier parameter of the retry when the start is the model rolled
  // out (no plan to move on: the first step, after a fail-safe episode) and the first
  // solve, with ipopt.mu_init (which suits a start at the last optimum), failed.
  double cold_start_mu_init = 1e-3;
  // Road rows of nodes whose car corners keep more than this margin [m] to the lane
  // edges at the warm start are left out of the NLP (checked at the solution, re-solved
  // with them if violated: exact). 0 keeps all rows.
  double road_screening_margin = 0.3;
  // The fallback after a failed solve and the fail-safe policy: the backup manoeuvre
  // tracked by feedback.
  BackupConfig backup;
  // A converged point is accepted only when every constraint and bound holds within
  // this absolute tolerance (checked by the controller, not trusted from Ipopt).
  double feasibility_tol = 1e-5;
  // Pad [MB] kept at the top of the heap (glibc mallopt M_TOP_PAD, process-wide, set by
  // the first controller) so that MUMPS's per-factorisation workspace is not returned
  // to the system and faulted in again every time; 0 leaves malloc alone.
  int malloc_top_pad_mb = 16;
  LinearSolver linear_solver = LinearSolver::ldlt;
  // Ipopt options (name, value as text), applied in order; typed by Ipopt's registry.
  // linear_solver is not among them: it is set from `linear_solver` above.
  std::vector<std::pair<std::string, std::string>> ipopt_options = default_ipopt_options();

  int horizon_steps() const;
  static std::vector<std::pair<std::string, std::string>> default_ipopt_options();
};

// The car the NLP, the envelope and the backup's braking plan with: a_comb_max at
// planning_accel_fraction (the planning a_max).
VehicleParams planning_car(const VehicleParams& car, const MpcConfig& config);

// Throws InputError naming the field when a value is out of range.
void validate(const MpcConfig& config, const std::string& origin);

// Reads the `mpc:` section of a YAML file (strict); missing keys keep the defaults.
MpcConfig load_mpc_config(const std::string& yaml_path);

// The file bundled with the project (config/mpc.yaml).
std::string default_mpc_file();

// Throws InputError if an option name is not an Ipopt option or its value does not
// parse as the option's type.
void check_ipopt_options(const std::vector<std::pair<std::string, std::string>>& options, const std::string& origin);

}  // namespace advroad
