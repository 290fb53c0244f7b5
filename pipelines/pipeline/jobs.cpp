#include "pipeline/jobs.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

#include "cermet/io/errors.hpp"

namespace cermet::pipeline {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

fs::path executable_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : self.parent_path();
}

namespace {

/// The programs print "<program>: error: ..." (cli::run_program) as their last word on failure.
std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, found, last;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("error") != std::string::npos) found = line;
  }
  return found.empty() ? last : found;
}

// The running children, for the signal handler: it forwards SIGINT/SIGTERM to them at once, so a
// signal that arrives just before waitpid() cannot leave them running. Lock-free atomics are
// async-signal-safe; 0 marks a free slot.
std::array<std::atomic<pid_t>, 256> g_children{};
volatile std::sig_atomic_t g_signal = 0;

void forward_signal(int sig) {
  g_signal = sig;
  for (auto& c : g_children) {
    const pid_t pid = c.load();
    if (pid > 0) ::kill(pid, sig);
  }
}

void remember_child(pid_t pid, bool running) {
  for (auto& c : g_children) {
    pid_t expected = running ? 0 : pid;
    if (c.compare_exchange_strong(expected, running ? pid : 0)) return;
  }
}

/// Installs forward_signal for SIGINT and SIGTERM while the jobs run; restores the earlier
/// handlers after. No SA_RESTART: the signal interrupts waitpid(), so that no new job starts.
class SignalForwarding {
 public:
  SignalForwarding() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = forward_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalForwarding() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalForwarding(const SignalForwarding&) = delete;
  SignalForwarding& operator=(const SignalForwarding&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

/// Starts the job's program with stdout and stderr into its log. fork + exec rather than
/// posix_spawn, for PR_SET_PDEATHSIG: a child gets SIGTERM when the pipeline dies, even by
/// SIGKILL, and never outlives it. Between fork and exec only async-signal-safe calls are made;
/// an exec failure comes back through a close-on-exec pipe.
pid_t spawn(const Job& job) {
  fs::create_directories(job.log.parent_path());
  std::vector<std::string> argv_storage{job.program.string()};
  argv_storage.insert(argv_storage.end(), job.args.begin(), job.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = job.log.string();
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0)
    throw io::InputError(io::input_message(job.program.string(), job.name, "cannot start"));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    int err = 0;
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) err = errno;
    // The parent may have died before prctl took effect.
    if (err == 0 && ::getppid() != parent) ::_exit(128 + SIGTERM);
    // The handlers of the parent are not the child's; a signal ignored by the parent stays so.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err == 0 && fd < 0) err = errno;
    if (err == 0 && (::dup2(fd, STDOUT_FILENO) < 0 || ::dup2(fd, STDERR_FILENO) < 0)) err = errno;
    if (err == 0) {
      ::close(fd);
      ::close(STDIN_FILENO);
      ::execv(argv[0], argv.data());
      err = errno;
    }
    [[maybe_unused]] const ssize_t n = ::write(report[1], &err, sizeof err);
    ::_exit(127);
  }
  const int fork_errno = errno;
  ::close(report[1]);
  if (pid < 0) {
    ::close(report[0]);
    throw io::InputError(io::input_message(
        job.program.string(), job.name, std::string("cannot start: ") + std::strerror(fork_errno)));
  }
  int child_errno = 0;
  ssize_t n;
  while ((n = ::read(report[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
  }
  ::close(report[0]);
  if (n == sizeof child_errno) {
    ::waitpid(pid, nullptr, 0);
    throw io::InputError(io::input_message(
        job.program.string(), job.name, std::string("cannot start: ") + std::strerror(child_errno),
        "the cermet executables built beside cermet-pipeline"));
  }
  return pid;
}

}  // namespace

std::vector<JobResult> run_jobs(std::vector<Job> jobs, int parallel,
                                const std::function<void(const std::string&)>& on_event) {
  parallel = std::max(1, parallel);
  std::set<std::string> finished;
  std::vector<bool> started(jobs.size(), false);
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::vector<JobResult> results;
  bool failed = false;
  const auto ready = [&](const Job& j) {
    return std::all_of(j.after.begin(), j.after.end(),
                       [&](const std::string& a) { return finished.count(a) > 0; });
  };
  const SignalForwarding forwarding;
  for (;;) {
    // Start what may start (nothing after a signal).
    for (std::size_t k = 0; k < jobs.size() && !failed && g_signal == 0; ++k) {
      if (started[k] || int(running.size()) >= parallel || !ready(jobs[k])) continue;
      started[k] = true;
      if (jobs[k].prepare) jobs[k].prepare();
      const pid_t pid = spawn(jobs[k]);
      running[pid] = {k, Clock::now()};
      remember_child(pid, true);
      // A signal between fork and remember_child() was not forwarded to this child.
      if (g_signal != 0) ::kill(pid, g_signal);
      on_event("  started  " + jobs[k].name);
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    remember_child(pid, false);
    const auto [k, t0] = it->second;
    running.erase(it);
    JobResult r;
    r.name = jobs[k].name;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (r.exit_code != 0) {
      failed = true;
      r.last_error_line = last_error_line(jobs[k].log);
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, " (%.1f s)", r.wall_s);
    on_event((r.exit_code == 0 ? "  finished " : "  FAILED   ") + r.name + buf +
             (r.exit_code == 0 ? "" : ": " + r.last_error_line));
    finished.insert(r.name);
    results.push_back(r);
  }
  if (g_signal != 0) {
    // Every child has been signalled and reaped: end as the signal would have ended us (exit
    // status 128 + signal for the shell), with the default action.
    const int sig = g_signal;
    ::signal(sig, SIG_DFL);
    ::raise(sig);
  }
  return results;
}

}  // namespace cermet::pipeline
