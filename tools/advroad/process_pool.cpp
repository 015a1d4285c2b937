#include "process_pool.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace advroad::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t task = 0;
  pid_t pid = -1;
  int fd = -1;  // the read end of its report pipe; -1 once at its end
  Clock::time_point start;
  std::string report;
};

// Reads what is there; closes the descriptor at its end.
void drain(Running& r, bool until_end) {
  char buffer[4096];
  while (r.fd >= 0) {
    const ssize_t n = ::read(r.fd, buffer, sizeof buffer);
    if (n > 0) {
      r.report.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
      ::close(r.fd);
      r.fd = -1;
    } else if (errno == EAGAIN && !until_end) {
      return;
    } else if (errno == EAGAIN) {
      pollfd p{r.fd, POLLIN, 0};
      ::poll(&p, 1, -1);
    }
  }
}

Running start(std::size_t task, const std::function<int(std::size_t, int)>& child) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot start a task: pipe failed: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("cannot start a task: fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    const int code = child(task, fds[1]);
    ::close(fds[1]);
    std::fflush(nullptr);
    std::_Exit(code);
  }
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
  return {task, pid, fds[0], Clock::now(), {}};
}

}  // namespace

bool TaskEnd::exited_ok() const { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

std::string TaskEnd::how() const {
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("exit {}", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

void run_in_processes(std::size_t total, int parallel, const std::function<int(std::size_t, int)>& child,
                      const std::function<void(const TaskEnd&)>& ended) {
  std::vector<Running> running;
  std::size_t next = 0, finished = 0;
  while (finished < total) {
    while (static_cast<int>(running.size()) < parallel && next < total) running.push_back(start(next++, child));
    // Reports are read as they come (a child never blocks on a full pipe); exits are
    // looked for at least every 50 ms.
    std::vector<pollfd> open;
    for (const Running& r : running)
      if (r.fd >= 0) open.push_back({r.fd, POLLIN, 0});
    if (open.empty()) {
      ::usleep(50'000);
    } else if (::poll(open.data(), open.size(), 50) < 0 && errno != EINTR) {
      throw std::runtime_error(std::string("waiting for the tasks failed: ") + std::strerror(errno));
    }
    for (std::size_t i = 0; i < running.size();) {
      Running& r = running[i];
      drain(r, false);
      int status = 0;
      const pid_t pid = ::waitpid(r.pid, &status, WNOHANG);
      if (pid < 0 && errno != EINTR) throw std::runtime_error(std::string("waiting for the tasks failed: ") + std::strerror(errno));
      if (pid != r.pid) {
        ++i;
        continue;
      }
      drain(r, true);
      TaskEnd end;
      end.task = r.task;
      end.status = status;
      end.wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
      end.report = std::move(r.report);
      end.finished = ++finished;
      end.total = total;
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      ended(end);
    }
  }
}

}  // namespace advroad::cli
