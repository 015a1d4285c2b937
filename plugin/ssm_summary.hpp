#pragma once
// SUMO's surrogate safety measures for the ego (its SSM device, ssm.xml): the
// conflicts SUMO logged between the ego and another vehicle (an encounter in which a
// measure passed its threshold: TTC below 3 s, DRAC above 3 m/s^2, PET below 2 s,
// SUMO's defaults), summarised for metrics.json.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace advroad {

// SUMO's options giving the ego (only) an SSM device that writes `file`.
std::vector<std::string> ssm_device_args(const std::string& ego_id, const std::filesystem::path& file);

struct SsmSummary {
  int conflicts = 0;
  std::optional<double> min_ttc_s, max_drac_mps2, min_pet_s;  // over the conflicts; empty: none measured
};

// Reads ssm.xml; nullopt when there is no such file. SUMO writes "NA" where a measure
// was not defined (no conflict point, say): those values are left out. A file cut
// short (a run that ended in an error) gives what it has.
std::optional<SsmSummary> read_ssm_summary(const std::filesystem::path& file);

// The same from the file's text.
SsmSummary ssm_summary_of(const std::string& xml);

}  // namespace advroad
