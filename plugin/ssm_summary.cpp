#include "ssm_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "sumo_xml.hpp"

namespace advroad {
namespace {

std::optional<double> number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;  // "NA"
  return v;
}

// Folds the `value` of every element `<name ...>` into `into` with `pick` (min or max).
template <typename Pick>
void fold(const std::string& xml, const std::string& name, std::optional<double>& into, Pick pick) {
  const std::string open = "<" + name + " ";
  for (std::size_t at = xml.find(open); at != std::string::npos; at = xml.find(open, at + 1))
    if (const std::optional<double> v = number(xml_attribute(xml, at, "value"))) into = into ? pick(*into, *v) : *v;
}

int count(const std::string& xml, const std::string& what) {
  int n = 0;
  for (std::size_t at = xml.find(what); at != std::string::npos; at = xml.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

std::vector<std::string> ssm_device_args(const std::string& ego_id, const std::filesystem::path& file) {
  // No spaces in a value: libtraci starts an external sumo through a shell command line.
  return {"--device.ssm.explicit", ego_id, "--device.ssm.measures", "TTC,DRAC,PET", "--device.ssm.trajectories", "false",
          "--device.ssm.file", file.string()};
}

SsmSummary ssm_summary_of(const std::string& xml) {
  SsmSummary s;
  s.conflicts = count(xml, "<conflict ");
  const auto lower = [](double a, double b) { return std::min(a, b); };
  const auto higher = [](double a, double b) { return std::max(a, b); };
  fold(xml, "minTTC", s.min_ttc_s, lower);
  fold(xml, "maxDRAC", s.max_drac_mps2, higher);
  fold(xml, "PET", s.min_pet_s, lower);
  return s;
}

std::optional<SsmSummary> read_ssm_summary(const std::filesystem::path& file) {
  const std::optional<std::string> xml = read_sumo_output(file);
  if (!xml) return std::nullopt;
  return ssm_summary_of(*xml);
}

}  // namespace advroad
