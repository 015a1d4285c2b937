#pragma once
// The controller's configuration for a run: the MPC file named by the scenario (or
// the default one), with the scenario's and then the command line's overrides.
#include <optional>
#include <string>

#include "mpc/mpc_config.hpp"
#include "scenario.hpp"

namespace advroad {

// InputError naming where a bad value came from: "--terminal" / "--horizon-s" for the
// command line's overrides, the scenario file for its own; also when SUMO's step
// length differs from the controller's sampling time.
MpcConfig controller_config(const Scenario& scenario, const std::optional<std::string>& terminal,
                            const std::optional<double>& horizon_s);

}  // namespace advroad
