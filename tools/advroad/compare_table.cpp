#include "compare_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>
#include <sstream>

#include "model/error.hpp"
#include "mpc/mpc_config.hpp"
#include "sim/metric_schema.hpp"

namespace advroad::cli {

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

namespace {

double parse_seconds(const std::string& item, std::string text) {
  if (!text.empty() && text.back() == 's') text.pop_back();  // "2s" reads as "2"
  std::size_t used = 0;
  double value = NAN;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value) || !(value > 0))
    throw InputError("--variants item '" + item + "': the horizon after '@' must be 'long' or a positive number of seconds");
  return value;
}

// The paper's table (SPEC section 7): mean solve time [s], mean combined acceleration
// [m/s^2]; NaN where it gives none.
struct PaperEntry {
  const char* road;
  const char* terminal;
  double horizon_s, solve_time_mean_s, comb_acc_mean;
};
constexpr PaperEntry kPaper[] = {
    {"country", "none", 14, 0.4273, 1.1696},          {"country", "zero-velocity", 14, 0.4301, 1.0640},
    {"country", "dd-adaptive", 14, 0.4251, 1.1783},   {"country", "dd-fixed", 14, 0.4284, 1.1774},
    {"country", "dd-adaptive", 2, 0.0428, 0.9834},    {"country", "nndk-adaptive", 2, 0.0506, NAN},
    {"city", "none", 9, 0.3183, 1.0729},              {"city", "zero-velocity", 9, 0.2242, 0.7850},
    {"city", "dd-adaptive", 9, 0.3040, 1.1105},       {"city", "dd-fixed", 9, 0.2659, 1.1066},
    {"city", "dd-adaptive", 2, 0.0368, 0.8815},       {"city", "nndk-adaptive", 2, 0.0545, NAN},
};

std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }

const nlohmann::json* metric(const RunCell& cell, const std::string& key) {
  if (!cell.metrics || !cell.metrics->is_object()) return nullptr;
  const auto it = cell.metrics->find(key);
  return it == cell.metrics->end() ? nullptr : &*it;
}

std::optional<double> paper_value(const RoadRuns& road, const RunCell& cell, const std::string& key) {
  const std::optional<PaperFigures> paper = paper_figures(road.road, cell.terminal, cell.horizon_s);
  if (!paper) return std::nullopt;
  if (key == metric_key::solve_time_mean_s) return paper->solve_time_mean_s;
  if (key == metric_key::comb_acc_mean) return paper->comb_acc_mean;
  return std::nullopt;
}

std::string markdown_cell(const RoadRuns& road, const RunCell& cell, const MetricSpec& row) {
  if (!cell.metrics) return "no metrics";
  const std::string key = row.key;
  const nlohmann::json* v = metric(cell, key);
  std::string text;
  if (key == metric_key::completed) {
    const bool done = v && v->is_boolean() && v->get<bool>();
    const nlohmann::json* outcome = metric(cell, metric_key::outcome);
    text = done ? "yes" : "no" + (outcome && outcome->is_string() ? " (" + outcome->get<std::string>() + ")" : std::string());
  } else if (v && v->is_number()) {
    text = fmt::format(fmt::runtime(row.column.format), v->get<double>());
  } else {
    text = "n/a";
  }
  if (const std::optional<double> paper = paper_value(road, cell, key)) text += fmt::format(" (paper {:.4f})", *paper);
  return text;
}

std::string csv_number(std::optional<double> v) { return v ? fmt::format("{:.6g}", *v) : ""; }

std::string csv_cell(const RunCell& cell, const std::string& key) {
  const nlohmann::json* v = metric(cell, key);
  if (!v) return "";
  if (v->is_boolean()) return v->get<bool>() ? "true" : "false";
  if (v->is_number()) return csv_number(v->get<double>());
  if (v->is_string()) return csv_field(v->get<std::string>());
  return "";
}

std::string road_label(const RoadRuns& road) { return road.road + " (long horizon " + format_seconds(road.long_horizon_s) + " s)"; }

}  // namespace

double VariantSpec::resolve(double scenario_horizon_s, double long_horizon_s) const {
  switch (horizon) {
    case Horizon::seconds: return seconds;
    case Horizon::long_horizon: return long_horizon_s;
    case Horizon::scenario: return scenario_horizon_s;
  }
  return scenario_horizon_s;
}

std::vector<VariantSpec> parse_variants(const std::string& list) {
  std::vector<VariantSpec> out;
  std::set<std::string> seen;
  std::stringstream in(list);
  for (std::string raw; std::getline(in, raw, ',');) {
    const std::string item = trim(raw);
    if (item.empty()) continue;
    VariantSpec v;
    v.text = item;
    const auto at = item.find('@');
    v.terminal = trim(item.substr(0, at));
    try {
      parse_terminal(v.terminal);
    } catch (const InputError& e) {
      throw InputError("--variants item '" + item + "': " + e.what());
    }
    if (at != std::string::npos) {
      const std::string horizon = trim(item.substr(at + 1));
      if (horizon == "long") {
        v.horizon = VariantSpec::Horizon::long_horizon;
      } else {
        v.horizon = VariantSpec::Horizon::seconds;
        v.seconds = parse_seconds(item, horizon);
      }
    }
    if (!seen.insert(item).second) throw InputError("--variants lists '" + item + "' twice");
    out.push_back(v);
  }
  if (out.empty()) throw InputError("--variants lists no variant");
  return out;
}

std::string format_seconds(double seconds) { return fmt::format("{:.10g}", seconds); }

std::string run_folder_name(const std::string& terminal, double horizon_s) { return terminal + "-" + format_seconds(horizon_s) + "s"; }

std::optional<PaperFigures> paper_figures(const std::string& road, const std::string& terminal, double horizon_s) {
  for (const PaperEntry& e : kPaper)
    if (road == e.road && terminal == e.terminal && std::abs(horizon_s - e.horizon_s) < 1e-9)
      return PaperFigures{finite(e.solve_time_mean_s), finite(e.comb_acc_mean)};
  return std::nullopt;
}

std::string comparison_markdown(const std::vector<VariantSpec>& variants, const std::vector<RoadRuns>& roads) {
  std::ostringstream out;
  out << "| road | metric |";
  for (const VariantSpec& v : variants) out << ' ' << v.text << " |";
  out << "\n|---|---|";
  for (std::size_t i = 0; i < variants.size(); ++i) out << "---|";
  out << '\n';
  std::vector<std::string> missing;
  for (const RoadRuns& road : roads) {
    bool first = true;
    for (const MetricSpec* row : table_metrics()) {
      out << "| " << (first ? road_label(road) : road.road) << " | " << row->column.label << " |";
      first = false;
      for (const RunCell& cell : road.cells) out << ' ' << markdown_cell(road, cell, *row) << " |";
      out << '\n';
    }
    for (std::size_t i = 0; i < road.cells.size() && i < variants.size(); ++i)
      if (!road.cells[i].metrics) missing.push_back(road.road + " " + variants[i].text + ": " + road.cells[i].error);
  }
  if (!missing.empty()) {
    out << "\nRuns without metrics:\n";
    for (const std::string& m : missing) out << "- " << m << '\n';
  }
  return out.str();
}

std::string comparison_csv(const std::vector<VariantSpec>& variants, const std::vector<RoadRuns>& roads) {
  std::ostringstream out;
  out << "road,long_horizon_s,metric";
  for (const VariantSpec& v : variants) out << ',' << csv_field(v.text);
  out << '\n';
  auto line = [&](const RoadRuns& road, const std::string& key, auto value_of) {
    out << csv_field(road.road) << ',' << format_seconds(road.long_horizon_s) << ',' << key;
    for (const RunCell& cell : road.cells) out << ',' << value_of(cell);
    out << '\n';
  };
  for (const RoadRuns& road : roads) {
    line(road, "horizon_s", [](const RunCell& c) { return format_seconds(c.horizon_s); });
    for (const MetricSpec* row : table_metrics()) {
      const std::string key = row->key;
      line(road, key, [&](const RunCell& c) { return csv_cell(c, key); });
      if (row->column.paper) line(road, key + "_paper", [&](const RunCell& c) { return csv_number(paper_value(road, c, key)); });
      if (key == metric_key::completed)
        line(road, metric_key::outcome, [](const RunCell& c) { return csv_cell(c, metric_key::outcome); });
    }
  }
  return out.str();
}

}  // namespace advroad::cli
