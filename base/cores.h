// The cores this process may run on: the CPUs of its affinity mask, which is what a Slurm task,
// a container or `taskset` gives it (std::thread::hardware_concurrency counts the machine's).
#pragma once

namespace wheelwear::base {

// At least 1.
int UsableCores();

}  // namespace wheelwear::base
