#include "pipeline/jobs.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

#include "cermet/io/errors.hpp"

extern char** environ;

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

pid_t spawn(const Job& job) {
  fs::create_directories(job.log.parent_path());
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
  std::vector<std::string> argv_storage{job.program.string()};
  argv_storage.insert(argv_storage.end(), job.args.begin(), job.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, job.program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw io::InputError(io::input_message(job.program.string(), job.name,
                                           std::string("cannot start: ") + std::strerror(rc),
                                           "the cermet executables built beside cermet-pipeline"));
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
  for (;;) {
    // Start what may start.
    for (std::size_t k = 0; k < jobs.size() && !failed; ++k) {
      if (started[k] || int(running.size()) >= parallel || !ready(jobs[k])) continue;
      started[k] = true;
      if (jobs[k].prepare) jobs[k].prepare();
      running[spawn(jobs[k])] = {k, Clock::now()};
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
  return results;
}

}  // namespace cermet::pipeline
