// The --variants syntax, the paper's figures and the table of advroad compare
// (tools/advroad/compare_table.hpp).
#include <gtest/gtest.h>

#include <sstream>

#include "compare_table.hpp"
#include "model/error.hpp"
#include "table_text.hpp"
#include "sim/metric_schema.hpp"

namespace advroad::cli {
namespace {

using advroad::testing::split_lines;

std::vector<std::string> fields(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, sep);) out.push_back(f);
  return out;
}

TEST(Variants, Syntax) {
  const auto v = parse_variants("none@long, dd-adaptive@2,dd-fixed@9.5s,zero-velocity");
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].terminal, "none");
  EXPECT_EQ(v[0].text, "none@long");
  EXPECT_DOUBLE_EQ(v[0].resolve(2, 14), 14);
  EXPECT_DOUBLE_EQ(v[1].resolve(3, 14), 2);
  EXPECT_DOUBLE_EQ(v[2].resolve(2, 14), 9.5);
  EXPECT_DOUBLE_EQ(v[3].resolve(2.5, 14), 2.5);  // no '@': the scenario's horizon
}

TEST(Variants, DefaultIsThePapersColumnsAndNndk) {
  const auto v = parse_variants(kDefaultVariants);
  ASSERT_EQ(v.size(), 6u);
  const char* terminals[] = {"none", "zero-velocity", "dd-adaptive", "dd-fixed", "dd-adaptive", "nndk-adaptive"};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(v[i].terminal, terminals[i]);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(v[i].horizon, VariantSpec::Horizon::long_horizon);
  EXPECT_DOUBLE_EQ(v[4].resolve(3, 9), 2);
  EXPECT_DOUBLE_EQ(v[5].resolve(3, 9), 2);
}

TEST(Variants, BadItemsAreNamed) {
  auto message = [](const char* list) {
    try {
      parse_variants(list);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("dd-adaptive@2,fast@2").find("item 'fast@2'"), std::string::npos);
  EXPECT_NE(message("dd-adaptive@soon").find("'long' or a positive number"), std::string::npos);
  EXPECT_NE(message("dd-adaptive@-2").find("positive number"), std::string::npos);
  EXPECT_NE(message("dd-adaptive@").find("positive number"), std::string::npos);
  EXPECT_NE(message("none@2,none@2").find("twice"), std::string::npos);
  EXPECT_NE(message(" , ").find("no variant"), std::string::npos);
}

TEST(Paper, FiguresOfSpecSection7) {
  EXPECT_DOUBLE_EQ(*paper_figures("country", "none", 14)->solve_time_mean_s, 0.4273);
  EXPECT_DOUBLE_EQ(*paper_figures("city", "dd-fixed", 9)->comb_acc_mean, 1.1066);
  EXPECT_DOUBLE_EQ(*paper_figures("city", "dd-adaptive", 2)->comb_acc_mean, 0.8815);
  EXPECT_DOUBLE_EQ(*paper_figures("country", "nndk-adaptive", 2)->solve_time_mean_s, 0.0506);
  EXPECT_FALSE(paper_figures("country", "nndk-adaptive", 2)->comb_acc_mean);
  EXPECT_FALSE(paper_figures("city", "none", 14));  // the city's long horizon is 9 s
  EXPECT_FALSE(paper_figures("cross", "dd-adaptive", 2));
}

TEST(Table, RowsColumnsAndThePaperBeside) {
  const auto variants = parse_variants("dd-adaptive@2,none@2");
  RoadRuns city{"city", 9.0, {}};
  city.cells.push_back({"dd-adaptive", 2.0,
                        nlohmann::json{{"solve_time_mean_s", 0.0095}, {"comb_acc_mean", 0.8034}, {"completed", true},
                                       {"outcome", "completed"}, {"distance_m", 776.7}, {"road_departures", 0},
                                       {"min_edge_margin_m", 0.394}, {"max_abs_d_m", 0.19}, {"v_max_mps", 13.89},
                                       {"fallback_steps", 0}},
                        ""});
  city.cells.push_back({"none", 2.0, std::nullopt, "exit 2: bad input"});
  const std::string md = comparison_markdown(variants, {city});
  const auto md_lines = split_lines(md);
  const auto rows = table_metrics();
  ASSERT_EQ(rows.size(), 22u);
  ASSERT_GE(md_lines.size(), 2 + rows.size());
  EXPECT_EQ(md_lines[0], "| road | metric | dd-adaptive@2 | none@2 |");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string& line = md_lines[2 + i];
    EXPECT_NE(line.find("| " + std::string(rows[i]->column.label) + " |"), std::string::npos) << line;
    EXPECT_EQ(fields(line, '|').size(), 5u) << line;  // "", road, metric, two variants
  }
  EXPECT_NE(md_lines[2].find("0.0095 (paper 0.0368)"), std::string::npos) << md_lines[2];
  EXPECT_NE(md_lines[3].find("0.8034 (paper 0.8815)"), std::string::npos) << md_lines[3];
  EXPECT_NE(md_lines[2].find("no metrics"), std::string::npos);
  EXPECT_NE(md.find("city none@2: exit 2: bad input"), std::string::npos) << md;

  const auto csv = split_lines(comparison_csv(variants, {city}));
  EXPECT_EQ(csv[0], "road,long_horizon_s,metric,dd-adaptive@2,none@2");
  bool paper_row = false;
  for (const std::string& line : csv) {
    EXPECT_EQ(fields(line + ",", ',').size(), 5u) << line;
    if (line.rfind("city,9,solve_time_mean_s_paper,", 0) == 0) {
      paper_row = true;
      EXPECT_EQ(line, "city,9,solve_time_mean_s_paper,0.0368,");
    }
  }
  EXPECT_TRUE(paper_row);
}

TEST(Table, FailedTaskShowsTheOutcome) {
  const auto variants = parse_variants("none@2");
  RoadRuns country{"country", 14.0, {}};
  country.cells.push_back({"none", 2.0, nlohmann::json{{"completed", false}, {"outcome", "road_departure"}, {"road_departures", 1}}, ""});
  const std::string md = comparison_markdown(variants, {country});
  EXPECT_NE(md.find("| completed | no (road_departure) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| road departures | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| v max [m/s] | n/a |"), std::string::npos) << md;
}

}  // namespace
}  // namespace advroad::cli
