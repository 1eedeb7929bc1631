// Running Slurm's client programs (sbatch, squeue, sinfo, scancel) from the driver: an argument
// vector, never a shell line, with stdout and stderr captured.
#pragma once

#include <string>
#include <vector>

namespace penumbra::cli {

struct ProgramResult {
  int exitCode = -1;  // the exit status, 128 + N for signal N, 127 when it could not be started
  std::string out, err;
};

// Runs argv[0] (looked up on PATH) with argv and stdin from /dev/null; waits for it to end.
ProgramResult runProgram(const std::vector<std::string>& argv);

// The first line of `text` without trailing blanks ("" when empty).
std::string firstLine(const std::string& text);

}  // namespace penumbra::cli
