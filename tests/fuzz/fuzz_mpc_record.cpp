// libFuzzer target: the MPC record reader (mpcrec::read, what `ecodrive mpc-replay` loads), and the route it
// describes (route::buildRoute), as mpc-replay builds it next.
#include <exception>
#include <vector>

#include "mpc/mpc_record.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = eco::fuzz::writeScratch(data, size, ".mpc");
  try {
    eco::mpcrec::Header h;
    std::vector<eco::mpcrec::Solve> solves;
    eco::mpcrec::read(path, &h, &solves);
    const eco::route::Route r = eco::route::buildRoute(h.route);
    (void)r;
  } catch (const std::exception&) {
  }
  return 0;
}
