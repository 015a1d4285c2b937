#pragma once
// advroad compare, the parts without processes: the --variants syntax, the paper's
// figures (SPEC section 7) and the comparison table (Markdown and CSV).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace advroad::cli {

// The paper's five columns (none, zero-velocity, dd-adaptive, dd-fixed at the road's
// long horizon; dd-adaptive at 2 s) and nndk-adaptive at 2 s.
inline constexpr const char* kDefaultVariants =
    "none@long,zero-velocity@long,dd-adaptive@long,dd-fixed@long,dd-adaptive@2,nndk-adaptive@2";

// One column of a comparison: a terminal variant at a horizon, as written in
// --variants: TERMINAL@SECONDS, TERMINAL@long (the scenario's controller.long_horizon_s)
// or TERMINAL alone (the scenario's controller.horizon_s).
struct VariantSpec {
  enum class Horizon { seconds, long_horizon, scenario };
  std::string text;      // as written: the column header
  std::string terminal;  // a valid terminal name
  Horizon horizon = Horizon::scenario;
  double seconds = 0.0;  // with Horizon::seconds

  // The horizon [s] on a scenario with these horizons.
  double resolve(double scenario_horizon_s, double long_horizon_s) const;
};

// Parses a comma-separated list; InputError naming the item when a terminal name is
// unknown, a horizon is not "long" or a positive number, or the list is empty.
// Duplicate items are refused.
std::vector<VariantSpec> parse_variants(const std::string& list);

// The folder of a run under DIR/<scenario>/: "dd-adaptive-2s", "none-14s".
std::string run_folder_name(const std::string& terminal, double horizon_s);

// A horizon as written in labels and arguments: 2 -> "2", 2.5 -> "2.5".
std::string format_seconds(double seconds);

// The paper's closed-loop figures (SPEC section 7) for a road ("country", "city"),
// terminal and horizon; a field is absent where the paper gives none.
struct PaperFigures {
  std::optional<double> solve_time_mean_s;
  std::optional<double> comb_acc_mean;
};
std::optional<PaperFigures> paper_figures(const std::string& road, const std::string& terminal, double horizon_s);

// One cell of the table: the run of a variant on a road.
struct RunCell {
  std::string terminal;
  double horizon_s = 0.0;
  std::optional<nlohmann::json> metrics;  // absent: the run produced none
  std::string error;                      // why not, when absent
};

// One road (scenario) of the comparison: a cell per variant, in --variants order.
struct RoadRuns {
  std::string road;  // the scenario's name
  double long_horizon_s = 0.0;
  std::vector<RunCell> cells;
};

// The paper's layout: a row per (road, metric), a column per variant; our figures
// beside the paper's where it has them. The rows, their labels and number formats
// are the metrics schema's table columns (table_metrics() in sim/metric_schema.hpp).
std::string comparison_markdown(const std::vector<VariantSpec>& variants, const std::vector<RoadRuns>& roads);
// Same rows and columns, raw numbers; the paper's figures as rows "<key>_paper".
std::string comparison_csv(const std::vector<VariantSpec>& variants, const std::vector<RoadRuns>& roads);

// A list item without its surrounding blanks and tabs.
std::string trim(const std::string& text);

// A CSV field, quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);

}  // namespace advroad::cli
