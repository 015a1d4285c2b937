// advroad merge DIR... --out OUT: the shards of one `advroad compare|stress|falsify
// --shard I/N` job put back together (shard.hpp). The manifests are checked here, then
// the command itself runs in the folder the shards ran in, with their command line,
// --out OUT and --merge DIR for each shard: it reads its jobs' results from the shards
// instead of running them and writes the tables, JSON and plots a single run writes,
// recording this merge's command line as what made them (--merge-record, provenance.hpp).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "cli_common.hpp"
#include "model/error.hpp"
#include "shard.hpp"
#include "subcommand_program.hpp"

namespace advroad::cli {
namespace {

namespace fs = std::filesystem;

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
};

std::string absolute_path(const fs::path& p) { return fs::absolute(p).lexically_normal().string(); }

int run(const MergeOptions& o) {
  if (o.out.empty()) throw InputError("advroad merge needs --out DIR");
  const ShardSet set = read_shard_set(o.dirs);
  const std::string out = absolute_path(o.out);
  for (const fs::path& f : set.folders)
    if (absolute_path(f) == out) throw InputError("--out " + o.out + " is one of the shard folders");
  std::error_code ec;
  if (!fs::is_directory(set.cwd, ec))
    throw InputError(set.folders.front().string() + ": the shards ran in " + set.cwd + ", which is not a folder here");

  std::vector<std::string> args = {"advroad", set.command};
  args.insert(args.end(), set.arguments.begin(), set.arguments.end());
  args.push_back("--out=" + out);
  for (const fs::path& f : set.folders) args.push_back("--merge=" + absolute_path(f));
  args.push_back("--merge-record=" + merge_record(fs::current_path().string()));
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fprintf(stderr, "advroad merge: %zu shards of advroad %s (%zu jobs) into %s\n", set.folders.size(), set.command.c_str(),
               set.total, out.c_str());
  // Relative paths on the recorded command line are relative to where it ran.
  fs::current_path(set.cwd);
  const fs::path program = subcommand_program(set.command);
  std::fflush(nullptr);
  ::execv(program.c_str(), argv.data());
  std::fprintf(stderr, "advroad merge: error: cannot run %s: %s\n", program.c_str(), std::strerror(errno));
  return kFailed;
}

}  // namespace

void add_merge_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand("merge", "Put the shards of an advroad compare, stress or falsify --shard run together");
  cmd->add_option("dirs", o->dirs, "Shard folders (shard-<I>-of-<N>), or the --out folder holding them")->required();
  cmd->add_option("--out", o->out, "Output folder: what the command writes in a single run")->required();
  cmd->footer(
      "The shards must be all N of one job: the same command line (but --shard, --out and, for compare and stress, --jobs; for compare, --threads), "
      "run in the same "
      "folder, with the same seed, by programs built from the same source revision. Exit codes: those of the command; 2 when the shards are not one whole job.");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace advroad::cli
