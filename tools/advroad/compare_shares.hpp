#pragma once
// advroad compare --shares: the study's plots and its Markdown document (the table
// itself is share_table.hpp).
#include <filesystem>
#include <string>
#include <vector>

#include "share_table.hpp"

namespace advroad::cli {

// <scenario>_shares.png per scenario in `out`: mean time loss and mean speed of all
// trips, of the fleet's and of the uncontrolled traffic's against the share. Returns
// the paths written (none for a scenario without a run with metrics).
std::vector<std::string> write_share_plots(const std::vector<ShareRun>& runs, const std::filesystem::path& out);

// table.md: what was run, the table, what its columns are, the plots and run folders.
std::string share_document(const std::vector<std::string>& scenarios, const std::string& variant, std::size_t runs, int jobs,
                           const std::string& table, const std::vector<std::string>& plots, const std::filesystem::path& out);

}  // namespace advroad::cli
