#pragma once
// The warm start of each solve (SPEC section 3): the previous plan moved on by one step
// (three schemes, see WarmStart::build), and the RK4 rollout of the curvilinear model
// it shares with the fail-safe extension of a plan.
#include <string_view>

#include "mpc/backup_tracker.hpp"
#include "mpc/nlp.hpp"
#include "mpc/terminal_set.hpp"

namespace advroad::mpc {

// The last accepted solution, kept as a warm start and for the fallback's backup offset.
struct Plan {
  PrimalDual point;
  std::string_view form = "none";  // the terminal set's constraint form
  int age = 0;                     // steps since it was computed
  bool valid = false;
  bool full_accel = false;  // solved with the full a_max (the planning margin's retry)
  BrakeCap brake_cap;        // the cap its inputs were solved within (TerminalSet::brake_cap)
  // The backup manoeuvre the last fallback step predicted (states and inputs in the
  // NLP's layout, no multipliers), empty after an accepted solve: the warm start
  // after a fallback at short horizons, since the car followed it and not the plan.
  std::vector<double> backup_x;
  // The lateral offset the backup holds: the measured d at the first fallback step
  // after an accepted solve (set when backup_x is empty).
  double backup_d = 0.0;
};

// One RK4 step of the full curvilinear model, curvature looked up at each stage; v does
// not go below 0 (braking ends at a standstill).
PathState<double> rk4_path_step(const PathState<double>& x, const Input<double>& u, const RoadView& road,
                                double wheelbase, double ts);

class WarmStart {
 public:
  WarmStart(const OcpLayout& layout, const MpcConfig& config, const VehicleParams& car)
      : layout_(layout),
        config_(config),
        car_(car),
        plan_car_(planning_car(car, config)),
        steering_(car, config.backup, plan_car_.a_comb_max, config.feasibility_brake_fraction, config.ts) {}

  // The start of the next solve, x_0 = measured: the plan of the previous step with one
  // stage inserted (inserting), after a fallback the backup manoeuvre it predicted
  // shifted by one step (from_backup; horizons up to 4 s, warm_start.cpp says why) or
  // the older plan shifted by its age + 1 (from_plan), or without either the model
  // rolled out (cold).
  // Returns whether the start is the rollout (no plan to move on).
  bool build(PrimalDual& start, const Plan& plan, const PathState<double>& measured, const RoadView& road,
             const TerminalSet& terminal_set, const TerminalChoice& terminal) const;

  void from_plan(PrimalDual& start, const Plan& plan, bool with_duals, const RoadView& road,
                 const TerminalSet& terminal_set, const TerminalChoice& terminal) const;
  void inserting(PrimalDual& start, const Plan& plan, const RoadView& road, const TerminalSet& terminal_set,
                 const TerminalChoice& terminal) const;
  void cold(PrimalDual& start, const PathState<double>& measured, const RoadView& road,
            const TerminalSet& terminal_set, const TerminalChoice& terminal) const;
  void from_backup(PrimalDual& start, const Plan& plan) const;
  // Where inserting() puts its new stage.
  int insertion_node(const Plan& plan) const;
  void set_initial_state(PrimalDual& point, const PathState<double>& measured) const;

 private:
  int N() const { return layout_.N; }
  void shift_nodes(const std::vector<double>& src, std::vector<double>& dst, int shift, bool multipliers) const;
  void shift_rows(const std::vector<double>& src, std::vector<double>& dst, int shift) const;

  OcpLayout layout_;
  const MpcConfig& config_;
  VehicleParams car_;
  VehicleParams plan_car_;  // U(v) of the planning margin: the cold rollout stays inside it
  BackupTracker steering_;  // the cold rollout's lateral feedback (the backup's law)
};

}  // namespace advroad::mpc
