#pragma once
// Runs the `nanoteleop` program (NANOTELEOP_CLI, set by tests/apps/CMakeLists.txt) with its stdout and stderr
// captured, for the end-to-end tests of tests/apps/.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace nanoteleop::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadFile(const std::string& path) {
  std::ifstream file(path);
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

/// A file name under the test temporary directory unique to this process and call (ctest runs the cases of one
/// file as parallel processes).
inline std::string UniqueTempPath(const std::string& prefix, const std::string& stem) {
  static int counter = 0;
  return ::testing::TempDir() + "/" + prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) +
         "_" + stem;
}

/// Lines in `text` (its '\n' characters).
inline int CountLines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

/// The number after `"key": ` in a JSON dump (NaN when absent or null).
inline double JsonNumber(const std::string& json, const std::string& key) {
  const std::string needle = "\"" + key + "\": ";
  const auto at = json.find(needle);
  if (at == std::string::npos) return std::nan("");
  const char* begin = json.c_str() + at + needle.size();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  return end == begin ? std::nan("") : value;
}

/// `nanoteleop ARGUMENTS </dev/null`; the capture files are removed afterwards.
inline CliResult RunCli(const std::string& arguments) {
  const std::string stem = UniqueTempPath("cli", "run");
  const std::string command =
      std::string(NANOTELEOP_CLI) + " " + arguments + " >" + stem + ".out 2>" + stem + ".err </dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadFile(stem + ".out");
  result.err = ReadFile(stem + ".err");
  std::remove((stem + ".out").c_str());
  std::remove((stem + ".err").c_str());
  return result;
}

}  // namespace nanoteleop::testing
