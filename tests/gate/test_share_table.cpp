// The --shares syntax and the share study's table of advroad compare
// (tools/advroad/share_table.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "model/error.hpp"
#include "table_text.hpp"
#include "share_table.hpp"

namespace advroad::cli {
namespace {

using advroad::testing::split_lines;

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string error_of(const std::string& list) {
  try {
    parse_shares(list);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Shares, Syntax) {
  EXPECT_EQ(parse_shares("0,0.1, 0.3,1"), (std::vector<double>{0.0, 0.1, 0.3, 1.0}));
  EXPECT_EQ(parse_shares("1,0"), (std::vector<double>{1.0, 0.0}));  // the order given
  EXPECT_EQ(format_share(0.3), "0.3");
  EXPECT_EQ(format_share(1.0), "1");
  EXPECT_EQ(share_folder_name(0.0), "share-0");
}

TEST(Shares, BadListsNameTheItem) {
  EXPECT_EQ(error_of("0,1.5"), "--shares item '1.5': a share must be a fraction in [0, 1]");
  EXPECT_EQ(error_of("-0.1"), "--shares item '-0.1': a share must be a fraction in [0, 1]");
  EXPECT_EQ(error_of("0.3x"), "--shares item '0.3x': a share must be a fraction in [0, 1]");
  EXPECT_EQ(error_of("nan"), "--shares item 'nan': a share must be a fraction in [0, 1]");
  EXPECT_EQ(error_of("0.3,0.30"), "--shares lists share 0.3 twice");
  EXPECT_NE(error_of(" , ").find("--shares lists no share"), std::string::npos);
  EXPECT_NE(error_of("").find("--shares lists no share"), std::string::npos);
}

ShareRun run_of(double share, nlohmann::json metrics) { return {"city-fleet", share, std::move(metrics), ""}; }

TEST(ShareTable, ARowPerShareWithTheNetworkAndFleetColumns) {
  const std::vector<ShareRun> runs = {
      run_of(0.0, {{"outcome", "completed"}, {"controlled_vehicles", 0}, {"fleet_vehicles", 0}, {"network_trips", 12},
                   {"network_mean_time_loss_s", 2.5}}),
      run_of(0.3, {{"outcome", "completed"}, {"controlled_vehicles", 4}, {"fleet_vehicles", 3}, {"network_trips", 12},
                   {"network_mean_time_loss_s", 3.25}, {"fleet_min_gap_m", 4.5}, {"fleet_solve_time_mean_s", 0.004}}),
      {"city-fleet", 1.0, std::nullopt, "exit 3"},
  };
  const std::vector<std::string> csv = split_lines(share_csv(runs));
  ASSERT_EQ(csv.size(), 4u);  // header and a row per share
  const std::vector<std::string> header = fields(csv[0]);
  ASSERT_EQ(header.size(), share_columns().size() + 3);
  EXPECT_EQ(header[0], "scenario");
  EXPECT_EQ(header[1], "share");
  EXPECT_EQ(header.back(), "outcome");
  for (const char* key : {"controlled_vehicles", "network_mean_travel_time_s", "network_mean_time_loss_s", "network_halts",
                          "fleet_vehicles", "fleet_collisions", "fleet_road_departures", "fleet_red_light_entries", "fleet_min_gap_m",
                          "fleet_min_edge_margin_m", "fleet_fallback_steps", "fleet_solve_time_mean_s"})
    EXPECT_NE(std::find(header.begin(), header.end(), key), header.end()) << key;
  auto cell = [&](std::size_t row, const std::string& key) {
    const std::vector<std::string> f = fields(csv[row]);
    return f.at(static_cast<std::size_t>(std::find(header.begin(), header.end(), key) - header.begin()));
  };
  EXPECT_EQ(cell(1, "share"), "0");
  EXPECT_EQ(cell(1, "controlled_vehicles"), "0");
  EXPECT_EQ(cell(1, "fleet_min_gap_m"), "");  // no fleet, no gap
  EXPECT_EQ(cell(2, "share"), "0.3");
  EXPECT_EQ(cell(2, "network_mean_time_loss_s"), "3.25");
  EXPECT_EQ(cell(3, "outcome"), "no metrics");

  const std::vector<std::string> md = split_lines(share_markdown(runs));
  ASSERT_GE(md.size(), 5u);
  EXPECT_NE(md[0].find("| scenario | share | controlled vehicles |"), std::string::npos);
  EXPECT_NE(md[3].find("| city-fleet | 0.3 | 4 |"), std::string::npos);
  EXPECT_NE(md[3].find("| 4.00 |"), std::string::npos);  // the mean solve time in ms
  EXPECT_NE(share_markdown(runs).find("- city-fleet share 1: exit 3"), std::string::npos);
}

}  // namespace
}  // namespace advroad::cli
