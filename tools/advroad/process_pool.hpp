#pragma once
// Tasks run as child processes, a few at a time: advroad compare (each task execs
// `advroad run`: libsumo holds one simulation per process) and advroad stress (each
// task is one closed-loop run: Ipopt/MUMPS keep global state, so processes rather
// than threads).
#include <cstddef>
#include <functional>
#include <string>

namespace advroad::cli {

// How a task's process ended, as the parent sees it.
struct TaskEnd {
  std::size_t task = 0;
  int status = 0;       // waitpid's status
  double wall_s = 0.0;  // from fork to exit
  std::string report;   // what the child wrote to its report descriptor
  std::size_t finished = 0, total = 0;  // for a progress line "[finished/total]"

  bool exited_ok() const;
  // "exit 3", "killed by signal 9 (Killed)".
  std::string how() const;
};

// Runs tasks 0 .. total-1 in that order, each in a forked child, at most `parallel`
// at a time. In the child, `child(task, report_fd)` runs and its result is the
// child's exit code (report_fd closes on exec). In the parent, `ended` is called for
// each task as it ends, in the order they end. std::runtime_error when a child
// cannot be started.
void run_in_processes(std::size_t total, int parallel, const std::function<int(std::size_t task, int report_fd)>& child,
                      const std::function<void(const TaskEnd&)>& ended);

}  // namespace advroad::cli
