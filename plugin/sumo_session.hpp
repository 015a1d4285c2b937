#pragma once
// A SUMO simulation for one run: its command line from the scenario, the start (with
// SUMO's own messages captured, so that a refused start is one line with SUMO's
// reason) and the close on every path, so that SUMO's outputs are complete.
#include <filesystem>
#include <string>
#include <vector>

#include "scenario.hpp"
#include "sumo_api.hpp"

namespace advroad {

// sumo (or sumo-gui) with the scenario's network, traffic and options, SUMO's outputs
// (fcd.xml, ssm.xml of the ego's SSM device, and with a fleet tripinfo.xml and summary.xml) written into `sumo_out_dir`.
std::vector<std::string> sumo_command(const Scenario& scenario, bool gui, int seed, const std::filesystem::path& sumo_out_dir);

// SUMO's error as one line: "Error: x\n In file 'f'\n At line 4" -> "x In file 'f' At
// line 4" (the first "Error:" line and its indented continuation; else every line).
std::string sumo_error_line(const std::string& text);

// Started by the constructor, closed by close() or the destructor (errors there are
// dropped: the run's outcome is already known).
class SumoSession {
 public:
  // InputError "<scenario file>: SUMO refused to start: <SUMO's reason>". SUMO's
  // start messages go to a file in `log_dir` meanwhile, then to stderr.
  SumoSession(sumo::SumoApi& api, const std::vector<std::string>& args, const std::string& scenario_file,
              const std::filesystem::path& log_dir);
  ~SumoSession();
  SumoSession(const SumoSession&) = delete;
  SumoSession& operator=(const SumoSession&) = delete;

  sumo::SumoApi& api() { return api_; }
  void close() { api_.close(); }

 private:
  sumo::SumoApi& api_;
};

}  // namespace advroad
