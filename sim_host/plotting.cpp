#include "plotting.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <system_error>
#include <vector>

namespace usv::sim {

namespace {

std::filesystem::path find_plot_script() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path beside = exe.parent_path().parent_path() / "share" / "usv-formation" / "plot_results.py";
    if (std::filesystem::exists(beside, ec)) {
      return beside;
    }
  }
  return std::filesystem::path(USV_SOURCE_PLOT_SCRIPT);
}

/// Runs argv[0] with arguments, stdout/stderr inherited unless quiet; returns the exit status or -1.
int run_process(const std::vector<std::string>& args, bool quiet) {
  // The child inherits unflushed output, which its freopen would write a second time.
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    return -1;
  }
  if (pid == 0) {
    if (quiet) {
      if (std::freopen("/dev/null", "w", stdout) == nullptr || std::freopen("/dev/null", "w", stderr) == nullptr) {
        _exit(127);
      }
    }
    std::vector<char*> argv;
    for (const std::string& a : args) {
      argv.push_back(const_cast<char*>(a.c_str()));
    }
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) {
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

bool plot_paper_results(const std::filesystem::path& out_dir, std::string& message) {
  const char* env_python = std::getenv("USV_PYTHON");
  const std::string python = env_python != nullptr ? env_python : "/usr/bin/python3";
  std::error_code ec;
  if (!std::filesystem::exists(python, ec)) {
    message = "plots skipped: " + python + " not found (install python3-matplotlib); data written";
    return false;
  }
  if (run_process({python, "-c", "import matplotlib"}, true) != 0) {
    message = "plots skipped: matplotlib missing for " + python + " (apt-get install python3-matplotlib); data written";
    return false;
  }
  const std::filesystem::path script = find_plot_script();
  if (!std::filesystem::exists(script, ec)) {
    message = "plots skipped: plot script " + script.string() + " not found; data written";
    return false;
  }
  const int status = run_process({python, script.string(), out_dir.string()}, false);
  if (status != 0) {
    message = "plotting failed: " + script.string() + " exited with status " + std::to_string(status);
    return false;
  }
  return true;
}

}  // namespace usv::sim
