#include "run_config.hpp"

#include <cmath>

#include "model/error.hpp"

namespace advroad {

MpcConfig controller_config(const Scenario& sc, const std::optional<std::string>& terminal,
                            const std::optional<double>& horizon_s) {
  MpcConfig config = load_mpc_config(sc.controller.config_file.empty() ? default_mpc_file() : sc.controller.config_file);
  try {
    config.terminal = parse_terminal(terminal.value_or(sc.controller.terminal));
  } catch (const InputError& e) {
    throw InputError((terminal ? std::string("--terminal") : sc.file + ": controller.terminal") + ": " + e.what());
  }
  config.horizon_s = horizon_s.value_or(sc.controller.horizon_s);
  if (sc.controller.lambda) config.adaptive_kmax.lambda = *sc.controller.lambda;
  if (!sc.controller.network_file.empty()) config.nndk.network_file = sc.controller.network_file;
  validate(config, horizon_s ? "--horizon-s" : sc.file);
  if (std::abs(sc.sumo.step_length - config.ts) > 1e-12)
    throw InputError(sc.file + ": sumo.step_length " + std::to_string(sc.sumo.step_length) +
                     " must equal the controller's sampling time " + std::to_string(config.ts));
  return config;
}

}  // namespace advroad
