#pragma once
/// @file cli_run.hpp
/// Runs the built `hppm` CLI as a process from a test: its stdout, its stderr (through a
/// temporary file) and its exit code. Header-only; tests that use it define HPPM_CLI_PATH.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "child_process.hpp"  // readAll, lines

namespace hppm::test {

struct CliRun {
  int code = -1;    ///< exit code; -1 when the process did not exit normally
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// `s` quoted for /bin/sh.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  q += '\'';
  return q;
}

/// Runs `command` through /bin/sh. ctest runs every test case in its own process, in
/// parallel: the pid keeps the stderr files apart.
inline CliRun runShell(const std::string& command) {
  static int counter = 0;
  const std::string err_file = ::testing::TempDir() + "hppm_stderr_" + std::to_string(::getpid()) +
                               "_" + std::to_string(++counter);
  std::string cmd = command;
  cmd += " 2>";
  cmd += shellQuote(err_file);
  CliRun run;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return run;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) run.out.append(buf, n);
  const int status = ::pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = readAll(err_file);
  std::remove(err_file.c_str());
  return run;
}

/// Runs `hppm ARGS...` (each argument quoted), after `prefix` (e.g. "timeout 60 " or
/// environment assignments).
inline CliRun runHppm(const std::vector<std::string>& args, const std::string& prefix = "") {
  std::string cmd = prefix + shellQuote(HPPM_CLI_PATH);
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
  for (const auto& a : args) {
    cmd += ' ';
    cmd += shellQuote(a);
  }
  return runShell(cmd);
}

/// Runs `hppm` with `args`, a shell-syntax argument text (e.g. "--domain 71 status"), after
/// `prefix`.
inline CliRun runHppmLine(const std::string& args, const std::string& prefix = "") {
  std::string cmd = prefix + shellQuote(HPPM_CLI_PATH);
  cmd += ' ';
  cmd += args;
  return runShell(cmd);
}

}  // namespace hppm::test
