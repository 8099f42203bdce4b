// hppmd: the HPPM planning daemon. Everything lives in hppm::server (hppm_server_core);
// this file only hands over the command line (Nav2's <exe>_core + tiny main pattern).
#include "hppm/server/server.hpp"

int main(int argc, char** argv) {
  return hppm::server::daemonMain(argc, argv);
}
