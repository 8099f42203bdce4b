#include "command.hpp"

namespace hppm::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      planCommand(),
      mapsCommand(),
      statusCommand(),
  };
  return list;
}

}  // namespace hppm::cli
