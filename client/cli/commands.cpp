#include "command.hpp"

namespace hppm::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      planCommand(),
  };
  return list;
}

}  // namespace hppm::cli
