#include "compare_shares.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "plot/fleet_plots.hpp"

namespace advroad::cli {
namespace {

namespace fs = std::filesystem;

double number(const ShareRun& run, const char* key) {
  if (!run.metrics) return NAN;
  const auto it = run.metrics->find(key);
  return it != run.metrics->end() && it->is_number() ? it->get<double>() : NAN;
}

}  // namespace

std::vector<std::string> write_share_plots(const std::vector<ShareRun>& runs, const fs::path& out) {
  std::vector<std::string> scenarios;
  for (const ShareRun& run : runs)
    if (std::find(scenarios.begin(), scenarios.end(), run.scenario) == scenarios.end()) scenarios.push_back(run.scenario);
  std::vector<std::string> written;
  for (const std::string& name : scenarios) {
    std::vector<const ShareRun*> mine;
    for (const ShareRun& run : runs)
      if (run.scenario == name && run.metrics) mine.push_back(&run);
    if (mine.empty()) continue;
    std::sort(mine.begin(), mine.end(), [](const ShareRun* a, const ShareRun* b) { return a->share < b->share; });
    std::vector<double> shares;
    for (const ShareRun* run : mine) shares.push_back(run->share);
    auto series = [&](const std::string& label, const char* key) {
      ShareSeries s{label, {}};
      for (const ShareRun* run : mine) s.values.push_back(number(*run, key));
      return s;
    };
    const std::vector<ShareSeries> loss = {series("all trips", "network_mean_time_loss_s"),
                                           series("fleet", "network_fleet_mean_time_loss_s"),
                                           series("uncontrolled", "network_others_mean_time_loss_s")};
    const std::vector<ShareSeries> speed = {series("all trips", "network_mean_speed_mps"),
                                            series("fleet", "network_fleet_mean_speed_mps"),
                                            series("uncontrolled", "network_others_mean_speed_mps")};
    const std::string path = (out / (name + "_shares.png")).string();
    share_study_figure(shares, loss, speed, name + ": the network against the fleet's share").save(path);
    written.push_back(path);
  }
  return written;
}

std::string share_document(const std::vector<std::string>& scenarios, const std::string& variant, std::size_t runs, int jobs,
                           const std::string& table, const std::vector<std::string>& plots, const fs::path& out) {
  std::string doc = "# Fleet shares compared (advroad compare --shares)\n\nScenarios:";
  for (const std::string& s : scenarios) doc.append(" ").append(s);
  doc += fmt::format(". Variant: {}. {} runs, {} at a time.\n\n", variant, runs, jobs);
  doc += table;
  doc +=
      "\nA row per share of the departing passenger cars the controller drives (the same seed, so the same cars at "
      "a share and a superset at a larger one). Share 0: no controlled vehicle, SUMO's driver has the ego too. "
      "Network columns: every trip of SUMO's tripinfo.xml (those under way at the run's end with their figures so "
      "far); fleet and uncontrolled time loss leave the ego out. Fleet columns: the fleet's vehicles while the "
      "controller drove them (totals, and the worst min gap and edge margin). Mean solve time: wall clock on this "
      "machine, parallel runs sharing its cores.\n";
  if (!plots.empty()) {
    doc += "\nPlots:";
    for (const std::string& p : plots) doc.append(" ").append(fs::relative(p, out).string());
    doc += "\n";
  }
  doc += "\nEach run's folder: <scenario>/share-<share>/ (metrics.json, fleet.csv, tripinfo.xml, fleet_trips.png, run.log).\n";
  return doc;
}

}  // namespace advroad::cli
