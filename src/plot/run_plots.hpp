#pragma once
// Plots of closed-loop runs (log.csv): one run in detail, several runs overlaid.
#include <string>
#include <utility>
#include <vector>

#include "model/vehicle.hpp"
#include "plot/figure.hpp"
#include "sim/step_record.hpp"

namespace advroad {

// Heading-dependent road bounds on d: the largest (smallest) d for which all four
// road constraints hold at heading mu with lane half-widths w_left, w_right:
//   d_upper = w_l - l_r sin mu - C_w(mu),  d_lower = -w_r - l_r sin mu + C_w(mu),
//   C_w = W_c/2 cos mu + L_c/2 |sin mu|.
double road_bound_upper(double mu, double w_left, const VehicleParams& car);
double road_bound_lower(double mu, double w_right, const VehicleParams& car);

// The detail plots of one run, by file name (speed.png, lateral.png, curvature.png,
// inputs.png, solve_time.png, and leader.png when a vehicle was ahead at some step:
// the gap and both speeds over time); `title` heads every figure.
std::vector<std::pair<std::string, plot::Figure>> run_figures(const std::vector<StepRecord>& records, const VehicleParams& car,
                                                             const std::string& title);

// Writes run_figures into out_dir (created if missing; its parent must exist) and
// returns the paths written. InputError naming the file when one cannot be written.
std::vector<std::string> write_run_plots(const std::vector<StepRecord>& records, const VehicleParams& car,
                                         const std::string& out_dir, const std::string& title);

struct LabelledRun {
  std::string label;
  std::vector<StepRecord> records;
};

// Several runs overlaid, by suffix: "speed" (v over s with the speed limit) and
// "lateral" (d over s with the road bounds at mu = 0), the limit and bounds taken
// from the run that got furthest along s.
std::vector<std::pair<std::string, plot::Figure>> overlay_figures(const std::vector<LabelledRun>& runs, const VehicleParams& car,
                                                                 const std::string& title);

// Writes overlay_figures as PREFIX_speed.png and PREFIX_lateral.png; returns the paths.
std::vector<std::string> write_run_overlay(const std::vector<LabelledRun>& runs, const VehicleParams& car, const std::string& prefix,
                                           const std::string& title);

}  // namespace advroad
