#include "fleet_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "model/error.hpp"
#include "sim/metric_schema.hpp"
#include "sumo_xml.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;

double number_or_zero(const std::string& text) { return text.empty() ? 0.0 : std::strtod(text.c_str(), nullptr); }

void add_trip(TripTotals& t, const Trip& trip) {
  t.mean_duration_s += trip.duration_s;  // sums until averaged
  t.mean_time_loss_s += trip.time_loss_s;
  if (const double v = trip.mean_speed_mps(); std::isfinite(v)) {
    t.mean_speed_mps += v;
    ++t.timed_trips;
  }
  t.halts += trip.halts;
  ++t.trips;
}

void average(TripTotals& t) {
  if (t.timed_trips > 0) t.mean_speed_mps /= t.timed_trips;
  if (t.trips == 0) return;
  t.mean_duration_s /= t.trips;
  t.mean_time_loss_s /= t.trips;
}

std::string optional_number(const std::optional<double>& v, const char* format = "{:.3f}") {
  return v ? fmt::format(fmt::runtime(format), *v) : "";
}

}  // namespace

double Trip::mean_speed_mps() const { return duration_s > 0 ? route_length_m / duration_s : NAN; }

std::vector<Trip> read_trips(const fs::path& tripinfo) {
  std::vector<Trip> out;
  const std::string trips = read_sumo_output(tripinfo).value_or("");
  for (std::size_t at = trips.find("<tripinfo "); at != std::string::npos; at = trips.find("<tripinfo ", at + 1)) {
    Trip t;
    t.id = xml_attribute(trips, at, "id");
    t.duration_s = number_or_zero(xml_attribute(trips, at, "duration"));
    t.route_length_m = number_or_zero(xml_attribute(trips, at, "routeLength"));
    t.time_loss_s = number_or_zero(xml_attribute(trips, at, "timeLoss"));
    t.halts = std::lround(number_or_zero(xml_attribute(trips, at, "waitingCount")));
    out.push_back(std::move(t));
  }
  return out;
}

std::optional<NetworkFigures> read_network_figures(const fs::path& dir, const std::string& ego_id,
                                                   const std::set<std::string>& fleet_ids) {
  if (!fs::exists(dir / "tripinfo.xml")) return std::nullopt;
  NetworkFigures n;
  for (const Trip& trip : read_trips(dir / "tripinfo.xml")) {
    add_trip(n.all, trip);
    if (fleet_ids.count(trip.id)) add_trip(n.fleet, trip);
    else if (trip.id != ego_id) add_trip(n.others, trip);
  }
  for (TripTotals* t : {&n.all, &n.fleet, &n.others}) average(*t);
  const std::string steps = read_sumo_output(dir / "summary.xml").value_or("");
  for (std::size_t at = steps.find("<step "); at != std::string::npos; at = steps.find("<step ", at + 1))
    n.max_halting = std::max(n.max_halting, static_cast<int>(number_or_zero(xml_attribute(steps, at, "halting"))));
  return n;
}

void write_fleet_csv(const fs::path& file, const std::vector<FleetRow>& rows) {
  std::ofstream out(file);
  if (!out) throw InputError(file.string() + ": cannot be written");
  out << "id,depart_s,arrive_s,end,distance_m,road_departures,collisions,red_light_entries,min_gap_m,"
         "min_edge_margin_m,comb_acc_mean,fallback_steps,solve_time_mean_s,solve_time_p95_s\n";
  for (const FleetRow& r : rows) {
    const RunMetrics& m = r.metrics;
    out << fmt::format("{},{:.2f},{},{},{:.2f},{},{},{},{},{:.4f},{:.4f},{},{:.6f},{:.6f}\n", r.id, r.depart_s,
                       optional_number(r.arrive_s, "{:.2f}"), r.end, m.distance_m, m.road_departures, r.collisions,
                       r.tally.red_light_entries, optional_number(r.tally.min_gap_m), m.min_edge_margin_m, m.comb_acc_mean,
                       m.fallback_steps, m.solve_time_mean_s, m.solve_time_p95_s);
  }
}

void put_fleet_metrics(nlohmann::json& j, const FleetSummary& fleet) {
  int collisions = 0, departures = 0, red = 0, fallbacks = 0, errors = 0, arrived = 0;
  std::optional<double> min_gap, min_margin;
  double comfort = 0.0, solve_time = 0.0;
  long steps = 0;
  int driven = 0;  // vehicles with at least one step
  const auto lower = [](std::optional<double>& into, double v) { into = std::min(into.value_or(v), v); };
  for (const FleetRow& r : fleet.rows) {
    collisions += r.collisions;
    departures += r.metrics.road_departures;
    red += r.tally.red_light_entries;
    fallbacks += r.metrics.fallback_steps;
    errors += r.end == "error" ? 1 : 0;
    arrived += r.arrive_s ? 1 : 0;
    if (r.tally.min_gap_m) lower(min_gap, *r.tally.min_gap_m);
    if (r.steps > 0) {
      lower(min_margin, r.metrics.min_edge_margin_m);
      comfort += r.metrics.comb_acc_mean;
      solve_time += r.metrics.solve_time_mean_s * r.steps;
      steps += r.steps;
      ++driven;
    }
  }
  put_metric(j, "fleet_vehicles", static_cast<int>(fleet.rows.size()));
  put_metric(j, "fleet_skipped", fleet.skipped);
  put_metric(j, "fleet_collisions", collisions);
  put_metric(j, "fleet_road_departures", departures);
  put_metric(j, "fleet_red_light_entries", red);
  put_metric(j, "fleet_fallback_steps", fallbacks);
  put_metric(j, "fleet_errors", errors);
  put_metric(j, "fleet_arrived", arrived);
  if (min_gap) put_metric(j, "fleet_min_gap_m", *min_gap);
  if (min_margin) put_metric(j, "fleet_min_edge_margin_m", *min_margin);
  if (driven > 0) put_metric(j, "fleet_comb_acc_mean", comfort / driven);
  if (steps > 0) put_metric(j, "fleet_solve_time_mean_s", solve_time / static_cast<double>(steps));
  put_metric(j, "fleet_threads", fleet.threads);
  if (const auto& n = fleet.network) {
    put_metric(j, "network_trips", n->all.trips);
    put_metric(j, "network_mean_travel_time_s", n->all.mean_duration_s);
    put_metric(j, "network_mean_time_loss_s", n->all.mean_time_loss_s);
    if (n->all.timed_trips > 0) put_metric(j, "network_mean_speed_mps", n->all.mean_speed_mps);
    put_metric(j, "network_halts", n->all.halts);
    put_metric(j, "network_max_halting", n->max_halting);
    if (n->fleet.trips > 0) put_metric(j, "network_fleet_mean_time_loss_s", n->fleet.mean_time_loss_s);
    if (n->others.trips > 0) put_metric(j, "network_others_mean_time_loss_s", n->others.mean_time_loss_s);
    if (n->fleet.timed_trips > 0) put_metric(j, "network_fleet_mean_speed_mps", n->fleet.mean_speed_mps);
    if (n->others.timed_trips > 0) put_metric(j, "network_others_mean_speed_mps", n->others.mean_speed_mps);
  }
}

}  // namespace advroad
