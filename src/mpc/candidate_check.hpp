#pragma once
// The recursive-feasibility check of one MPC step (SPEC section 8.1): the candidate the
// guarantee rests on, the previous accepted plan shifted to the measured state plus
// the backup manoeuvre for the steps it no longer covers, checked against every
// constraint of this step's NLP. For the model the candidate is feasible whenever the
// previous plan was and the terminal set is recursively feasible; a violation means
// the plant's mismatch (or a terminal set that is not recursively feasible) broke the
// recursion, and a failed solve with a feasible candidate is the solver's fault.
//
// Construction, from a plan of age a (a fallback steps since it was solved):
//  - inputs: the plan's u_{a+1} .. u_N (FallbackPolicy::copy_plan), then a + 1 steps
//    of the backup manoeuvre of SPEC 8.1 from the candidate's own state (backup_step:
//    d held, mu = 0, braking with what this NLP's U(v) leaves);
//  - states: x_0 = the measurement, then the inputs rolled forward through the NLP's
//    own implicit trapezoid (fixed-point iteration to machine precision, curvature at
//    each node's s as the NLP samples it), so the dynamics rows hold by construction
//    and every other row sees a dynamically consistent trajectory.
// Why not the fallback's feedback law (BackupTracker, FallbackPolicy::extend_with_backup):
// it brings mu to 0 only asymptotically (a second-order response, mpc.backup), rolled
// out with RK4, while the Z_DD and envelope sets fix mu_{N+1} = 0 at the node, and the
// count would charge the construction, not the plant. (The earlier fail-safe policy,
// which steered back to the centre line, left mu_{N+1} = 0 by up to 1.8e-3 rad where
// d_{N+1} != 0, with the model as plant, dd-envelope, at every bend exit.)
#include <limits>
#include <string_view>
#include <vector>

#include "mpc/fallback_policy.hpp"
#include "mpc/nlp.hpp"
#include "mpc/warm_start.hpp"

namespace advroad::mpc {

// Largest violation of a bound or row (in its own unit: m, rad, m/s, (m/s^2)^2, ...)
// a feasible candidate may have. Above the mismatch a kinematic plant (RK4) leaves
// against the NLP's trapezoid (measured below 1e-4 on the test roads) and the
// acceptance tolerance of a solution, far below what a dynamic plant's slip does to
// a plan that rides a constraint (centimetres in d, 1e-2 in the U(v) row).
inline constexpr double kCandidateTolerance = 1e-3;

struct CandidateVerdict {
  bool checked = false;  // a plan existed to build the candidate from
  double violation = 0.0;
  // The violated constraint group: "" (feasible), "dynamics", "input" (U(v), steering
  // and acceleration bounds), "road" (road rows, d bounds), "heading" (mu bounds),
  // "speed" (0 <= v <= the node's limit), "terminal" (the terminal set's rows and
  // bounds on x_{N+1}).
  std::string_view group = "";
  // What in the group: the row's piece ("envelope-row", "road", ...) or the bounded
  // variable ("mu", "v", ...).
  std::string_view detail = "";

  bool infeasible() const { return checked && !group.empty(); }
};

// One step of the NLP's discretisation, the implicit trapezoid: x+ solving
// x+ = x + ts/2 (f(x, u, kappa(s)) + f(x+, u, kappa(s+))).
PathState<double> trapezoid_step(const PathState<double>& x, const Input<double>& u, const RoadView& road,
                                 double wheelbase, double ts);

// One step of the backup manoeuvre in the NLP's discretisation from x (mu near 0):
// the steering that brings the trapezoid to mu = 0 at the next node (the discrete
// form of steady-state steering delta = atan(kappa L / (1 - d kappa)), exact where
// kappa varies along the step), and full braking inside accel_car's U(v), no further
// than a standstill, and no harder than max_brake (the NLP's bound on a at the node).
// Steering has priority in U(v) (project_to_admissible).
struct BackupStep {
  Input<double> input{0.0, 0.0};
  PathState<double> next{0.0, 0.0, 0.0, 0.0};
};
BackupStep backup_step(const PathState<double>& x, const RoadView& road, const VehicleParams& accel_car, double ts,
                       double max_brake = std::numeric_limits<double>::infinity());

// The candidate as an NLP point (layout of `nlp`), from a valid plan. accel_car: the
// car whose U(v) this NLP has (the planning margin's or the full a_max); the backup's
// inputs brake within the NLP's cap (SolveData::brake_cap).
void build_candidate(const Plan& plan, const FallbackPolicy& fallback, const OcpLayout& layout,
                     const PathState<double>& measured, const RoadView& road, const VehicleParams& accel_car,
                     double ts, std::vector<double>& x, const BrakeCap& brake_cap = {});

// x against the bounds and every row of the NLP with its current data (all road rows,
// screened or not).
CandidateVerdict check_candidate(PathFollowingNlp& nlp, const std::vector<double>& x, double tolerance);

}  // namespace advroad::mpc
