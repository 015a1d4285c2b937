// The process pool of advroad compare and stress (tools/advroad/process_pool.hpp):
// every task runs once in its own process, no more than `parallel` at a time, its
// report and exit status reach the parent, a large report does not block the child.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <string>

#include "process_pool.hpp"

namespace advroad::cli {
namespace {

TEST(ProcessPool, EveryTaskReportsOnce) {
  std::set<std::size_t> seen;
  std::size_t last_finished = 0;
  run_in_processes(
      7, 3,
      [](std::size_t task, int fd) {
        const std::string text = "task " + std::to_string(task);
        return ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) ? 0 : 1;
      },
      [&](const TaskEnd& end) {
        EXPECT_TRUE(end.exited_ok()) << end.how();
        EXPECT_EQ(end.report, "task " + std::to_string(end.task));
        EXPECT_TRUE(seen.insert(end.task).second);
        EXPECT_EQ(end.finished, ++last_finished);
        EXPECT_EQ(end.total, 7u);
      });
  EXPECT_EQ(seen.size(), 7u);
}

TEST(ProcessPool, ExitCodesSignalsAndLargeReports) {
  std::vector<TaskEnd> ends(3);
  run_in_processes(
      3, 2,
      [](std::size_t task, int fd) {
        if (task == 0) return 3;
        if (task == 1) ::raise(SIGKILL);
        const std::string big(1 << 20, 'x');  // more than a pipe holds
        for (std::size_t done = 0; done < big.size();) {
          const ssize_t n = ::write(fd, big.data() + done, big.size() - done);
          if (n <= 0) return 1;
          done += static_cast<std::size_t>(n);
        }
        return 0;
      },
      [&](const TaskEnd& end) { ends[end.task] = end; });
  EXPECT_EQ(ends[0].how(), "exit 3");
  EXPECT_FALSE(ends[0].exited_ok());
  EXPECT_EQ(ends[1].how().rfind("killed by signal 9", 0), 0u) << ends[1].how();
  EXPECT_TRUE(ends[2].exited_ok());
  EXPECT_EQ(ends[2].report.size(), 1u << 20);
}

}  // namespace
}  // namespace advroad::cli
