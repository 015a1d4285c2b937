#include "shard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <system_error>

#include "model/error.hpp"

namespace advroad::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kManifest = "shard.json";

// A whole non-negative decimal number, else nullopt.
std::optional<long> whole_number(const std::string& text) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stol(text);
}

Shard checked(const std::string& what, long index, long count) {
  if (count < 1) throw InputError(fmt::format("--shard {}: the number of shards N must be at least 1", what));
  if (index >= count)
    throw InputError(fmt::format("--shard {}: shard {} does not exist, I must be less than N = {} (shards are 0 to N-1)", what, index, count));
  return {static_cast<int>(index), static_cast<int>(count)};
}

long slurm_variable(const char* name, bool required, long fallback) {
  const char* value = std::getenv(name);
  if (!value || !*value) {
    if (!required) return fallback;
    throw InputError(fmt::format("--shard slurm: {} is not set (run it as a task of a Slurm job array, sbatch --array)", name));
  }
  const std::optional<long> n = whole_number(value);
  if (!n) throw InputError(fmt::format("--shard slurm: {}='{}' is not a whole number", name, value));
  return *n;
}

// `args` without the options named in `drop` (as "--opt VALUE" or "--opt=VALUE").
std::vector<std::string> without(const std::vector<std::string>& args, const std::vector<std::string>& drop) {
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto named = [&](const std::string& option) { return a == option || a.rfind(option + "=", 0) == 0; };
    const auto it = std::find_if(drop.begin(), drop.end(), named);
    if (it == drop.end()) {
      kept.push_back(a);
    } else if (a == *it) {
      ++i;  // its value
    }
  }
  return kept;
}

struct Manifest {
  fs::path folder;
  nlohmann::json j;
  int index = 0, count = 0;
};

Manifest read_manifest(const fs::path& folder) {
  const fs::path file = folder / kManifest;
  std::ifstream in(file);
  if (!in) throw InputError(folder.string() + ": not a shard folder (no " + kManifest + "; made by advroad ... --shard I/N)");
  Manifest m{folder, {}, 0, 0};
  try {
    m.j = nlohmann::json::parse(in);
    m.index = m.j.at("shard").at("index").get<int>();
    m.count = m.j.at("shard").at("count").get<int>();
    m.j.at("command").get<std::string>();
    m.j.at("arguments").get<std::vector<std::string>>();
    m.j.at("cwd").get<std::string>();
    m.j.at("source").get<std::string>();
    m.j.at("total_jobs").get<std::size_t>();
    m.j.at("jobs").get<std::vector<std::size_t>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not a shard manifest: " + e.what());
  }
  if (m.count < 1 || m.index < 0 || m.index >= m.count)
    throw InputError(fmt::format("{}: shard {}/{} is not a shard", file.string(), m.index, m.count));
  return m;
}

// A folder given to merge: a shard folder, or the --out of shard runs holding them.
std::vector<fs::path> shard_folders(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": no such folder");
  if (fs::exists(fs::path(dir) / kManifest, ec)) return {dir};
  std::vector<fs::path> found;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && name.rfind("shard-", 0) == 0 && fs::exists(e.path() / kManifest)) found.push_back(e.path());
  }
  if (found.empty()) throw InputError(dir + ": not a shard folder (no " + kManifest + ") and holds no shard-*-of-* folders");
  std::sort(found.begin(), found.end());
  return found;
}

std::string seed_text(const nlohmann::json& seed) { return seed.is_null() ? "none" : seed.dump(); }

}  // namespace

void add_shard_options(CLI::App* cmd, ShardOptions& o) {
  cmd->add_option("--shard", o.shard,
                  "Run only shard I/N of the job list (job j in shard j mod N, I from 0) into <--out>/shard-<I>-of-<N>/; "
                  "'slurm': I and N of this Slurm array task. Put the shards together with advroad merge");
  // From advroad merge only: not listed in --help.
  cmd->add_option("--merge", o.merge, "Shard folders to read instead of running the jobs")->group("");
  cmd->add_option("--merge-record", o.merge_record, "The merge's command line and folder (JSON), for the outputs' provenance")
      ->group("");
}

Shard parse_shard(const std::string& text) {
  if (text == "slurm") {
    const long id = slurm_variable("SLURM_ARRAY_TASK_ID", true, 0);
    const long count = slurm_variable("SLURM_ARRAY_TASK_COUNT", true, 0);
    const long min = slurm_variable("SLURM_ARRAY_TASK_MIN", false, 0);
    if (id < min) throw InputError(fmt::format("--shard slurm: SLURM_ARRAY_TASK_ID {} is below SLURM_ARRAY_TASK_MIN {}", id, min));
    return checked(fmt::format("slurm (task {} of {}, from {})", id, count, min), id - min, count);
  }
  const auto slash = text.find('/');
  const std::optional<long> index = slash == std::string::npos ? std::nullopt : whole_number(text.substr(0, slash));
  const std::optional<long> count = slash == std::string::npos ? std::nullopt : whole_number(text.substr(slash + 1));
  if (!index || !count) throw InputError("--shard '" + text + "' must be I/N (two whole numbers, 0 <= I < N) or slurm");
  return checked(text, *index, *count);
}

Shard shard_of(const ShardOptions& o) {
  if (o.shard.empty()) return {};
  if (!o.merge.empty()) throw InputError("--shard and --merge exclude each other");
  return parse_shard(o.shard);
}

std::vector<std::size_t> shard_jobs(std::size_t total, const Shard& shard) {
  std::vector<std::size_t> jobs;
  for (std::size_t j = 0; j < total; ++j)
    if (!shard.on() || j % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index)) jobs.push_back(j);
  return jobs;
}

fs::path shard_output_folder(const std::string& out, const Shard& shard) {
  if (!shard.on()) return out;
  return fs::path(out) / fmt::format("shard-{}-of-{}", shard.index, shard.count);
}

void write_shard_manifest(const fs::path& dir, const std::string& command, const Shard& shard, const nlohmann::json& seed,
                          const std::vector<std::size_t>& jobs, std::size_t total, const std::vector<std::string>& fixed_options) {
  // The command line is recorded so that `advroad merge` reruns the same command.
  std::vector<std::string> args = own_command_line();
  // argv: advroad <command> ARGS...
  args.erase(args.begin(), args.begin() + std::min<std::ptrdiff_t>(2, std::ssize(args)));
  std::vector<std::string> drop = {"--shard", "--out", "--merge"};
  drop.insert(drop.end(), fixed_options.begin(), fixed_options.end());
  const nlohmann::json manifest = {{"command", command},
                                   {"arguments", without(args, drop)},
                                   {"cwd", fs::current_path().string()},
                                   {"seed", seed},
                                   {"source", source_revision()},
                                   {"shard", {{"index", shard.index}, {"count", shard.count}}},
                                   {"total_jobs", total},
                                   {"jobs", jobs}};
  const fs::path tmp = dir / (std::string(kManifest) + ".tmp");
  std::ofstream(tmp) << manifest.dump(1) << '\n';
  fs::rename(tmp, dir / kManifest);
}

ShardSet read_shard_set(const std::vector<std::string>& dirs) {
  std::vector<Manifest> manifests;
  for (const std::string& d : dirs)
    for (const fs::path& f : shard_folders(d)) manifests.push_back(read_manifest(f));
  if (manifests.empty()) throw InputError("advroad merge needs the shard folders");
  const Manifest& first = manifests.front();
  const std::string name0 = first.folder.string();
  ShardSet set;
  set.command = first.j.at("command");
  set.arguments = first.j.at("arguments").get<std::vector<std::string>>();
  set.cwd = first.j.at("cwd");
  set.source = first.j.at("source");
  set.total = first.j.at("total_jobs");
  set.folders.resize(static_cast<std::size_t>(first.count));
  for (const Manifest& m : manifests) {
    const std::string name = m.folder.string();
    if (m.j.at("command") != set.command)
      throw InputError(fmt::format("{} is a shard of advroad {}, {} of advroad {}: not one job", name, m.j.at("command").get<std::string>(),
                                   name0, set.command));
    if (m.j.at("seed") != first.j.at("seed"))
      throw InputError(fmt::format("{} has seed {}, {} seed {}: not one job", name, seed_text(m.j.at("seed")), name0,
                                   seed_text(first.j.at("seed"))));
    if (m.j.at("arguments") != first.j.at("arguments") || m.j.at("cwd") != first.j.at("cwd") || m.j.at("total_jobs") != set.total)
      throw InputError(fmt::format("{} is a shard of another job than {} (its command line or folder differs)", name, name0));
    if (m.j.at("source") != set.source)
      throw InputError(fmt::format("{} was built from source {}, {} from {}: not one program", name, m.j.at("source").get<std::string>(),
                                   name0, set.source));
    if (m.count != first.count)
      throw InputError(fmt::format("{} is shard {}/{}, {} shard {}/{}: not one split", name, m.index, m.count, name0, first.index, first.count));
    fs::path& slot = set.folders[static_cast<std::size_t>(m.index)];
    if (!slot.empty()) throw InputError(fmt::format("{} and {} are both shard {}/{}", slot.string(), name, m.index, m.count));
    slot = m.folder;
  }
  for (std::size_t i = 0; i < set.folders.size(); ++i)
    if (set.folders[i].empty())
      throw InputError(fmt::format("shard {}/{} of advroad {} is missing (shard-{}-of-{}; the folders given hold {} of {})", i,
                                   set.folders.size(), set.command, i, set.folders.size(), manifests.size(), set.folders.size()));
  // Every job once, in the shard that the slicing gives it.
  set.owner.assign(set.total, set.folders.size());
  for (const Manifest& m : manifests) {
    const std::vector<std::size_t> expected = shard_jobs(set.total, {m.index, m.count});
    if (m.j.at("jobs").get<std::vector<std::size_t>>() != expected)
      throw InputError(fmt::format("{}: its job ids are not those of shard {}/{} of {} jobs", m.folder.string(), m.index, m.count, set.total));
    for (std::size_t j : expected) set.owner[j] = static_cast<std::size_t>(m.index);
  }
  return set;
}

ShardSet merge_sources(const std::vector<std::string>& dirs, const std::string& command, std::size_t total) {
  ShardSet set = read_shard_set(dirs);
  if (set.command != command)
    throw InputError(fmt::format("{} is a shard of advroad {}, not of advroad {}", set.folders.front().string(), set.command, command));
  if (set.total != total)
    throw InputError(fmt::format("{}: the shards ran {} jobs, this command lists {}", set.folders.front().string(), set.total, total));
  return set;
}

Provenance output_provenance(const ShardOptions& o, const ShardSet& merged, ConfigFiles files) {
  Provenance p = own_provenance(std::move(files));
  if (o.merge.empty()) return p;
  p.source = merged.source;
  if (p.source != source_revision())
    fmt::print(stderr, "warning: the shards were built from source {}, this program from {}\n", merged.source, source_revision());
  if (o.merge_record.empty()) return p;  // --merge given by hand: this command line
  try {
    const nlohmann::json record = nlohmann::json::parse(o.merge_record);
    p.command = record.at("command").get<std::vector<std::string>>();
    p.cwd = record.at("cwd").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError("--merge-record '" + o.merge_record + "' is not advroad merge's record: " + e.what());
  }
  return p;
}

std::string merge_record(const std::string& cwd) { return nlohmann::json{{"command", own_command_line()}, {"cwd", cwd}}.dump(); }

}  // namespace advroad::cli
