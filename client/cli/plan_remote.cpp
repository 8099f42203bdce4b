// `hppm plan` through hppmd. The DDS client library is not part of this build yet; this
// file is replaced when it is (see client/CMakeLists.txt).
#include <iostream>

#include "exit_codes.hpp"
#include "plan_support.hpp"

namespace hppm::cli {

int runRemotePlan(const GlobalOptions&, const PlanArgs&) {
  std::cerr << "hppm plan: error: planning through hppmd is not available in this build; "
               "use --local with a map file\n";
  return kExitUsage;
}

}  // namespace hppm::cli
