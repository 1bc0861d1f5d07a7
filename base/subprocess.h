// Running a program to completion with its output captured: how the daemon talks to Slurm's
// commands (sbatch, scontrol, scancel) and how the integration tests run the real binaries.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace wheelwear::base {

struct CommandResult {
  int exit_code = -1;  // -1 when it could not start, was killed by a signal or timed out
  std::string out;
  std::string err;
};

// Runs argv[0] (a path, or a name looked up in PATH) with the arguments, stdin from /dev/null,
// waits at most `timeout` (then kills it), captures stdout and stderr. `extra_env` entries
// ("NAME=value") are added to the inherited environment.
CommandResult RunCommand(const std::vector<std::string>& argv,
                         std::chrono::milliseconds timeout = std::chrono::seconds(60),
                         const std::vector<std::string>& extra_env = {});

// waitpid with a deadline: the exit code, 128 + N on death by signal N (as a shell says it), or
// -1 on a timeout (the process is then killed).
int WaitFor(int pid, std::chrono::milliseconds timeout);

}  // namespace wheelwear::base
