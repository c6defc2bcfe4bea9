// The capsflow command line; everything lives in the capsflow_app library so
// that tests can exercise it.
#include "commands.hpp"

int main(int argc, char** argv) { return capsflow::app::main_cli(argc, argv); }
