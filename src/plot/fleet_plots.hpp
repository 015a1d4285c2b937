#pragma once
// Figures of a fleet (penetration-rate) study: in one run, the trips of the fleet
// against those of the uncontrolled traffic (from SUMO's tripinfo.xml); over a share
// study (advroad compare --shares), the network's figures against the share.
#include <string>
#include <vector>

#include "plot/figure.hpp"

namespace advroad {

// A group of trips: each trip's average speed [m/s] and time loss [s].
struct TripGroup {
  std::string label;  // "fleet", "uncontrolled"
  std::vector<double> mean_speed_mps, time_loss_s;
};

// Two panels: the distribution of the trips' average speed and of their time loss,
// each group as a histogram of the fraction of its trips per bin (the same bins for
// all groups), its mean in the legend.
plot::Figure fleet_trips_figure(const std::vector<TripGroup>& groups, const std::string& title);

// One line of the share study: a value per share (NaN: none, e.g. no fleet at share 0).
struct ShareSeries {
  std::string label;
  std::vector<double> values;
};

// Two panels over the share: mean time loss [s] and mean speed [m/s], a line each.
plot::Figure share_study_figure(const std::vector<double>& shares, const std::vector<ShareSeries>& time_loss,
                                const std::vector<ShareSeries>& speed, const std::string& title);

}  // namespace advroad
