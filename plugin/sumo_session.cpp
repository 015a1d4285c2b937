#include "sumo_session.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "model/error.hpp"
#include "ssm_summary.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;

// SUMO reports a refused start (a malformed network, say) in several lines of its own
// on stderr, libtraci its connection attempts on stdout. While SUMO starts, both go to
// a file, so that the error can be one line with SUMO's reason; after a good start the
// text is passed on to stderr. (An external sumo writes into a pipe of libtraci,
// whose reader thread echoes the lines on our stdout and stderr.)
class OutputToFile {
 public:
  explicit OutputToFile(const fs::path& file) : path_(file) {
    flush();
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) return;
    for (int i = 0; i < 2; ++i) {
      saved_[i] = ::dup(kFds[i]);
      if (saved_[i] >= 0) ::dup2(fd, kFds[i]);
    }
    ::close(fd);
  }
  ~OutputToFile() { restore(); }
  OutputToFile(const OutputToFile&) = delete;
  OutputToFile& operator=(const OutputToFile&) = delete;

  void restore() {
    flush();
    for (int i = 0; i < 2; ++i) {
      if (saved_[i] < 0) continue;
      ::dup2(saved_[i], kFds[i]);
      ::close(saved_[i]);
      saved_[i] = -1;
    }
  }
  std::string text() const {
    std::ifstream in(path_);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
  }

 private:
  // Only these two: fflush(nullptr) would also wait for the lock of libtraci's pipe
  // from sumo, held by its reader thread (a deadlock).
  static void flush() {
    std::cout.flush();
    std::cerr.flush();
    std::fflush(stdout);
    std::fflush(stderr);
  }
  static constexpr int kFds[2] = {STDOUT_FILENO, STDERR_FILENO};
  fs::path path_;
  int saved_[2] = {-1, -1};
};

std::string joined(const std::vector<std::string>& files) { return fmt::format("{}", fmt::join(files, ",")); }

}  // namespace

std::vector<std::string> sumo_command(const Scenario& sc, bool gui, int seed, const fs::path& sumo_out_dir) {
  std::vector<std::string> args{gui ? "sumo-gui" : "sumo", "-n", sc.sumo.net};
  if (!sc.sumo.routes.empty()) args.insert(args.end(), {"-r", joined(sc.sumo.routes)});
  if (!sc.sumo.additional.empty()) args.insert(args.end(), {"-a", joined(sc.sumo.additional)});
  args.insert(args.end(), {"--step-length", std::to_string(sc.sumo.step_length), "--seed", std::to_string(seed),
                           "--collision.action", "warn", "--collision.check-junctions", "true",
                           // A collision is physical contact, not a gap below minGap.
                           "--collision.mingap-factor", "0", "--no-step-log", "true",
                           "--duration-log.disable", "true", "--no-warnings", "true"});
  // The sublane model keeps the ego's lateral offset; without it SUMO snaps the
  // ego to the lane centre and d is lost.
  bool has_lateral = false;
  for (const std::string& a : sc.sumo.args) has_lateral = has_lateral || a == "--lateral-resolution";
  if (!has_lateral) args.insert(args.end(), {"--lateral-resolution", "0.8"});
  if (sc.outputs.fcd) args.insert(args.end(), {"--fcd-output", (sumo_out_dir / "fcd.xml").string()});
  // A fleet's network-wide effect: every vehicle's trip (also those still under way when
  // the run ends) and the network each step.
  if (sc.fleet.active())
    args.insert(args.end(), {"--tripinfo-output", (sumo_out_dir / "tripinfo.xml").string(),
                             "--tripinfo-output.write-unfinished", "true", "--summary-output",
                             (sumo_out_dir / "summary.xml").string()});
  const std::vector<std::string> ssm = ssm_device_args(sc.ego.id, sumo_out_dir / "ssm.xml");
  args.insert(args.end(), ssm.begin(), ssm.end());
  if (gui) args.insert(args.end(), {"--start", "true", "--quit-on-end", "true"});
  args.insert(args.end(), sc.sumo.args.begin(), sc.sumo.args.end());
  return args;
}

std::string sumo_error_line(const std::string& text) {
  std::istringstream in(text);
  std::string out, all;
  bool in_error = false, found = false;
  for (std::string line; std::getline(in, line);) {
    const bool continuation = !line.empty() && (line[0] == ' ' || line[0] == '\t');
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const std::string trimmed = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    all += (all.empty() ? "" : " ") + trimmed;
    if (!found && trimmed.rfind("Error: ", 0) == 0) {
      found = in_error = true;
      out = trimmed.substr(7);
    } else if (in_error && continuation) {
      out += " " + trimmed;
    } else {
      in_error = false;
    }
  }
  return found ? out : all;
}

SumoSession::SumoSession(sumo::SumoApi& api, const std::vector<std::string>& args, const std::string& scenario_file,
                         const fs::path& log_dir)
    : api_(api) {
  if (!std::getenv("SUMO_HOME")) ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
  const fs::path log = log_dir / "sumo-start.log";  // removed after the start
  OutputToFile capture(log);
  try {
    api_.start(args);
  } catch (const sumo::SumoError& e) {
    // An external sumo's messages reach us through libtraci's reader thread, which
    // may still be echoing them: wait (at most 2 s) for SUMO's last line.
    if (api_.backend() == sumo::Backend::traci) {
      for (int i = 0; i < 40 && capture.text().find("Quitting (on error)") == std::string::npos; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    capture.restore();
    const std::string reason = sumo_error_line(capture.text());
    throw InputError(scenario_file + ": SUMO refused to start: " + (reason.empty() ? e.what() : reason));
  }
  capture.restore();
  std::cerr << capture.text();
  std::error_code ec;
  fs::remove(log, ec);
}

SumoSession::~SumoSession() {
  try {
    api_.close();
  } catch (...) {
  }
}

}  // namespace advroad
