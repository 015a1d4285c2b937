#pragma once
// Reading SUMO's output files (ssm.xml, tripinfo.xml, summary.xml) by scanning the
// text: their elements are flat, one per line, with the attributes SUMO writes, so a
// scan over tags needs no XML library and reads files of any size in one pass.
#include <filesystem>
#include <optional>
#include <string>

namespace advroad {

// The whole file; nullopt when it cannot be opened.
std::optional<std::string> read_sumo_output(const std::filesystem::path& file);

// The value of attribute `name` in the element that starts at `tag` (up to its '>');
// empty when absent.
std::string xml_attribute(const std::string& xml, std::size_t tag, const std::string& name);

}  // namespace advroad
