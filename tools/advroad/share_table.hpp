#pragma once
// advroad compare --shares, the parts without processes: the share list and the
// study's table (Markdown and CSV): a row per (scenario, share), the network-wide
// figures of every vehicle (metrics.json's network_* keys) and the fleet's figures
// (fleet_* keys) as columns.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace advroad::cli {

// Parses "0,0.1,0.3,1": fractions in [0, 1], in the order given. InputError naming the
// item when one is not a number or outside [0, 1], when one is given twice, or when
// the list is empty.
std::vector<double> parse_shares(const std::string& list);

// A share as written in folder names, labels and arguments: 0.3 -> "0.3", 1 -> "1".
std::string format_share(double share);

// The run folder of a share under DIR/<scenario>/: "share-0.3".
std::string share_folder_name(double share);

// One run of the study.
struct ShareRun {
  std::string scenario;  // its name
  double share = 0.0;
  std::optional<nlohmann::json> metrics;  // absent: the run produced none
  std::string error;                      // why not, when absent
};

// A column of the table: a metrics.json key, its Markdown header and number format.
struct ShareColumn {
  const char* key;
  const char* label;
  const char* format;  // fmt, of the value times `scale`
  double scale = 1.0;
};
// The columns after scenario and share, in their order.
const std::vector<ShareColumn>& share_columns();

// The table: header, a row per run in the order given, then the runs without metrics.
std::string share_markdown(const std::vector<ShareRun>& runs);
// Same rows; columns scenario, share, the keys of share_columns() (raw numbers; empty
// when the run has no such key, e.g. fleet_min_gap_m without a fleet), outcome.
std::string share_csv(const std::vector<ShareRun>& runs);

}  // namespace advroad::cli
