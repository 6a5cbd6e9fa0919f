#pragma once
// Runs a built program (no shell) with its stdout and stderr captured in files of a fresh temporary
// folder; for the command-line tests of tests/apps.
#include <string>
#include <vector>

namespace plv::test {

struct ProgramResult {
  int status = -1;  ///< exit status, or -1 if the program did not exit normally (signal, spawn failure)
  std::string out;  ///< everything written to stdout
  std::string err;  ///< everything written to stderr (or why the program could not be run)
};

/// Run program with args (argv[0] is program), stdin /dev/null, and wait for it.
ProgramResult run_program(const std::string& program, const std::vector<std::string>& args);

}  // namespace plv::test
