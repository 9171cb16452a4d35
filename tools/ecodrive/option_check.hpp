#pragma once
// The command line's number checks (params/option_check.hpp), under the command line's namespace.
#include "params/option_check.hpp"

namespace eco::cli {

using params::parseNumber;
using params::requireAboveUpTo;
using params::requireIntRange;
using params::requireRange;
using params::showNumber;

}  // namespace eco::cli
