#pragma once
/// Runs a command line through the shell for CLI tests and captures its exit code and output.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace usv::test {

struct Outcome {
  int status = -1;  ///< exit code, -1 when the process did not exit normally
  std::string out;
  std::string err;
};

inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `command` is run with stdout and stderr redirected to files unique to this process (CTest runs
/// test cases of one file in parallel processes).
inline Outcome run_command(const std::string& command) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(getpid());
  const auto out_file = dir / ("usv_test_stdout_" + tag + ".txt");
  const auto err_file = dir / ("usv_test_stderr_" + tag + ".txt");
  const std::string cmd = command + " >" + out_file.string() + " 2>" + err_file.string();
  const int raw = std::system(cmd.c_str());
  Outcome o;
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  o.out = read_all(out_file);
  o.err = read_all(err_file);
  std::filesystem::remove(out_file);
  std::filesystem::remove(err_file);
  return o;
}

}  // namespace usv::test
