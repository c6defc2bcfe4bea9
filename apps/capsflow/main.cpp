// The capsflow command line; everything lives in the capsflow_app library so
// that tests can exercise it.
#include "commands.hpp"
#include "wait_policy.hpp"

int main(int argc, char** argv) {
  capsflow::app::wait_passively_unless_told(argv);
  return capsflow::app::main_cli(argc, argv);
}
