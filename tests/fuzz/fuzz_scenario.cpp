// Fuzz target: the scenario parser (plugin/scenario.hpp, load_scenario).
//
// The input is the text of a scenario file. It is written to a scratch folder that
// also holds the files a scenario may name (net.xml, routes.xml, add.xml,
// vehicle.yaml, plant.yaml, mpc.yaml, network.json: stubs, the parser only checks
// that they exist), so the seeds reach every section. Bad input must be an
// InputError; an accepted scenario must satisfy the schema's rules.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "scenario.hpp"

using namespace advroad;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  for (const char* name : {"net.xml", "routes.xml", "add.xml", "vehicle.yaml", "plant.yaml", "mpc.yaml", "network.json"})
    fuzz::write_file(fuzz::scratch_file(name), "stub\n");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::scratch_file("scenario.yaml");
  fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  Scenario sc;
  if (!fuzz::accepts([&] { sc = load_scenario(path); })) return 0;

  // What load_scenario promises for a scenario it accepts.
  fuzz::check(!sc.name.empty(), "accepted a scenario without a name");
  fuzz::check(!sc.sumo.net.empty() && std::filesystem::exists(sc.sumo.net), "accepted a missing sumo.net");
  for (const std::string& f : sc.sumo.routes) fuzz::check(std::filesystem::exists(f), "accepted a missing route file");
  for (const std::string& f : sc.sumo.additional) fuzz::check(std::filesystem::exists(f), "accepted a missing additional file");
  fuzz::check(sc.sumo.step_length > 0 && std::isfinite(sc.sumo.step_length), "accepted step_length <= 0");
  fuzz::check(!sc.ego.route.empty() || (!sc.ego.from.empty() && !sc.ego.to.empty()), "accepted neither ego.route nor ego.from and ego.to");
  fuzz::check(sc.ego.route.empty() || (sc.ego.from.empty() && sc.ego.to.empty() && sc.ego.via.empty()), "accepted ego.route with ego.from/to/via");
  fuzz::check(sc.ego.depart_pos >= 0 && std::isfinite(sc.ego.depart_pos), "accepted depart_pos < 0");
  fuzz::check(sc.ego.depart_speed >= 0 && std::isfinite(sc.ego.depart_speed), "accepted depart_speed < 0");
  fuzz::check(std::filesystem::exists(sc.ego.vehicle_file), "accepted a missing vehicle file");
  fuzz::check(sc.controller.long_horizon_s > 0 && std::isfinite(sc.controller.long_horizon_s), "accepted long_horizon_s <= 0");
  fuzz::check(std::isfinite(sc.controller.horizon_s), "accepted a non-finite horizon_s");
  fuzz::check(!sc.controller.lambda || std::isfinite(*sc.controller.lambda), "accepted a non-finite lambda");
  fuzz::check(sc.end.time_limit_s > 0 && std::isfinite(sc.end.time_limit_s), "accepted time_limit_s <= 0");
  return 0;
}
