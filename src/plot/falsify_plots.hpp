#pragma once
// Figures of advroad falsify: the search's progress and the worst road found (the
// closed-loop detail of the worst case is run_figures, plot/run_plots.hpp).
#include <vector>

#include "plot/figure.hpp"
#include "road/road.hpp"
#include "sim/step_record.hpp"

namespace advroad {

// Each evaluation's objective (the smallest edge margin; penalised evaluations,
// whose start was outside the controller's feasible set, left out) and the
// best-so-far curve, over the evaluation index.
plot::Figure falsify_progress_figure(const std::vector<double>& objective, const std::vector<bool>& valid,
                                     const std::vector<double>& best_so_far, const std::string& title);

// The road from above: centreline, lane edges, the car's path (the records' centre
// of gravity) and where its margin was smallest.
plot::Figure falsify_road_figure(const Road& road, const std::vector<StepRecord>& records, const std::string& title);

}  // namespace advroad
