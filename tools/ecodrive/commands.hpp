#pragma once
// Subcommands of the `ecodrive` executable. Each takes the arguments after its name and returns the
// process exit code; each lives in its own cmd_*.cpp file.
#include <string>
#include <vector>

namespace eco::cli {

using Args = std::vector<std::string>;

int runCycle(const Args& args);  // cmd_cycle.cpp

}  // namespace eco::cli
