#pragma once
// Cluster runs: `advroad compare|stress|falsify ... --shard I/N` runs the I-th of N
// slices of the command's job list, and `advroad merge` puts the slices back together.
//
// A job list is what the command would run on one machine, in its order: compare's
// runs (scenario x variant), stress's cases (road x variant), falsify's restarts. Job j
// belongs to shard j mod N (round robin, so that long and short jobs spread over the
// shards). A shard writes into <--out>/shard-<I>-of-<N>/ what its jobs produced and
// shard.json, its manifest: the command line (without --shard, --out and the options
// that do not change results), the folder it ran in, the seed, the source revision
// the program was built from (provenance.hpp), I/N and the ids of the jobs it ran.
//
// `advroad merge DIR... --out OUT` checks that the manifests are N shards of one job
// (same command line, folder, seed and revision; every shard once) and then runs the command
// itself with --merge: instead of running its jobs the command reads them from the
// shards and writes its tables, JSON and plots as a single run would. The tables are
// therefore written by the same code in both cases.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "provenance.hpp"

namespace advroad::cli {

// The shard options of a command.
struct ShardOptions {
  std::string shard;               // --shard I/N or slurm; empty: every job
  std::vector<std::string> merge;  // --merge DIR (hidden, from advroad merge): read the jobs from these shards
  std::string merge_record;        // --merge-record (hidden, from advroad merge): its command line and folder, JSON
};
void add_shard_options(CLI::App* cmd, ShardOptions& o);

// I of N (0 <= I < N); count 0: no --shard.
struct Shard {
  int index = 0, count = 0;
  bool on() const { return count > 0; }
};

// "I/N", or "slurm": SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN when set) of
// SLURM_ARRAY_TASK_COUNT. InputError naming the text or the variable.
Shard parse_shard(const std::string& text);
// The options' shard (parse_shard of --shard; none without it).
Shard shard_of(const ShardOptions& o);

// The jobs of a shard among `total`: j with j mod N == I, ascending (all without --shard).
std::vector<std::size_t> shard_jobs(std::size_t total, const Shard& shard);

// The folder a command writes into: DIR, or DIR/shard-<I>-of-<N> with --shard.
std::filesystem::path shard_output_folder(const std::string& out, const Shard& shard);

// Writes DIR/shard.json. `fixed_options` are the command's options that do not change
// its results (e.g. --jobs), left out of the recorded command line; `seed` may be null.
void write_shard_manifest(const std::filesystem::path& dir, const std::string& command, const Shard& shard,
                          const nlohmann::json& seed, const std::vector<std::size_t>& jobs, std::size_t total,
                          const std::vector<std::string>& fixed_options);

// A validated set of shards: N folders of one job, shard I in folders[I].
struct ShardSet {
  std::string command;
  std::vector<std::string> arguments;  // the recorded command line after the command's name
  std::string cwd;
  std::string source;  // the revision the shards were built from
  std::size_t total = 0;
  std::vector<std::filesystem::path> folders;  // by shard index
  std::vector<std::size_t> owner;              // by job: the shard that ran it
};

// Reads the manifests of `dirs` (each a shard folder, or a folder holding
// shard-*-of-* folders). InputError (one line, naming the folder) when one is not a
// shard, when they are of different commands, command lines or seeds, when a shard is
// given twice or one is missing, when they were built from different revisions.
ShardSet read_shard_set(const std::vector<std::string>& dirs);

// For a command run with --merge: the set, checked against the command's own job
// list (`command`, `total` jobs). InputError when it is another command's or another
// job list's.
ShardSet merge_sources(const std::vector<std::string>& dirs, const std::string& command, std::size_t total);

// What made the command's output (provenance.hpp): this process's, or, with --merge,
// the merge's command line and folder (--merge-record) and the shards' revision.
// Call it before writing anything: InputError when --merge-record is not JSON.
Provenance output_provenance(const ShardOptions& o, const ShardSet& merged, ConfigFiles files);

// The --merge-record value advroad merge passes: its own command line and `cwd`.
std::string merge_record(const std::string& cwd);

}  // namespace advroad::cli
