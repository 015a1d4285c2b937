#include "share_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "compare_table.hpp"
#include "model/error.hpp"

namespace advroad::cli {
namespace {

double parse_share(const std::string& item) {
  std::size_t used = 0;
  double value = NAN;
  try {
    value = std::stod(item, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != item.size() || !(value >= 0.0 && value <= 1.0))
    throw InputError("--shares item '" + item + "': a share must be a fraction in [0, 1]");
  return value;
}

const nlohmann::json* value_of(const ShareRun& run, const char* key) {
  if (!run.metrics || !run.metrics->is_object()) return nullptr;
  const auto it = run.metrics->find(key);
  return it == run.metrics->end() || !it->is_number() ? nullptr : &*it;
}

std::string outcome_of(const ShareRun& run) {
  if (!run.metrics) return "no metrics";
  return run.metrics->value("outcome", std::string("?"));
}

}  // namespace

std::vector<double> parse_shares(const std::string& list) {
  std::vector<double> shares;
  std::stringstream in(list);
  for (std::string raw; std::getline(in, raw, ',');) {
    const std::string item = trim(raw);
    if (item.empty()) continue;
    const double share = parse_share(item);
    for (double seen : shares)
      if (seen == share) throw InputError("--shares lists share " + format_share(share) + " twice");
    shares.push_back(share);
  }
  if (shares.empty()) throw InputError("--shares lists no share (give fractions in [0, 1], e.g. --shares 0,0.1,0.3,1)");
  return shares;
}

std::string format_share(double share) { return fmt::format("{:g}", share); }

std::string share_folder_name(double share) { return "share-" + format_share(share); }

const std::vector<ShareColumn>& share_columns() {
  static const std::vector<ShareColumn> columns = {
      {"controlled_vehicles", "controlled vehicles", "{:.0f}"},
      // Every vehicle's trips (SUMO's tripinfo.xml).
      {"network_trips", "trips", "{:.0f}"},
      {"network_mean_travel_time_s", "mean travel time [s]", "{:.1f}"},
      {"network_mean_time_loss_s", "mean time loss [s]", "{:.2f}"},
      {"network_mean_speed_mps", "mean speed [m/s]", "{:.2f}"},
      {"network_halts", "halts", "{:.0f}"},
      {"network_fleet_mean_time_loss_s", "fleet time loss [s]", "{:.2f}"},
      {"network_others_mean_time_loss_s", "uncontrolled time loss [s]", "{:.2f}"},
      // The fleet's vehicles while the controller drove them.
      {"fleet_vehicles", "fleet vehicles", "{:.0f}"},
      {"fleet_collisions", "fleet collisions", "{:.0f}"},
      {"fleet_road_departures", "fleet departures", "{:.0f}"},
      {"fleet_red_light_entries", "fleet red-light entries", "{:.0f}"},
      {"fleet_min_gap_m", "fleet min gap [m]", "{:.2f}"},
      {"fleet_min_edge_margin_m", "fleet min edge margin [m]", "{:.3f}"},
      {"fleet_fallback_steps", "fleet fallbacks", "{:.0f}"},
      {"fleet_solve_time_mean_s", "fleet mean solve [ms]", "{:.2f}", 1e3},
  };
  return columns;
}

std::string share_markdown(const std::vector<ShareRun>& runs) {
  std::ostringstream out;
  out << "| scenario | share |";
  for (const ShareColumn& c : share_columns()) out << ' ' << c.label << " |";
  out << " outcome |\n|---|---|";
  for (std::size_t i = 0; i < share_columns().size(); ++i) out << "---|";
  out << "---|\n";
  for (const ShareRun& run : runs) {
    out << "| " << run.scenario << " | " << format_share(run.share) << " |";
    for (const ShareColumn& c : share_columns()) {
      const nlohmann::json* v = value_of(run, c.key);
      out << ' ' << (v ? fmt::format(fmt::runtime(c.format), v->get<double>() * c.scale) : std::string(run.metrics ? "n/a" : "-")) << " |";
    }
    out << ' ' << outcome_of(run) << " |\n";
  }
  bool header = false;
  for (const ShareRun& run : runs) {
    if (run.metrics) continue;
    if (!header) out << "\nRuns without metrics:\n";
    header = true;
    out << "- " << run.scenario << " share " << format_share(run.share) << ": " << run.error << '\n';
  }
  return out.str();
}

std::string share_csv(const std::vector<ShareRun>& runs) {
  std::ostringstream out;
  out << "scenario,share";
  for (const ShareColumn& c : share_columns()) out << ',' << c.key;
  out << ",outcome\n";
  for (const ShareRun& run : runs) {
    out << csv_field(run.scenario) << ',' << format_share(run.share);
    for (const ShareColumn& c : share_columns()) {
      const nlohmann::json* v = value_of(run, c.key);
      out << ',' << (v ? fmt::format("{:.6g}", v->get<double>()) : "");
    }
    out << ',' << csv_field(outcome_of(run)) << '\n';
  }
  return out.str();
}

}  // namespace advroad::cli
