#pragma once
// Stopping a capsule run from outside: SIGINT (Ctrl-C) or SIGTERM (kill, a
// batch system's time limit) only set a flag; the time loop looks at it after
// each step, writes a checkpoint and stops cleanly (docs/user-guide.md). A
// second signal while stopping ends the process at once, with the default
// action of that signal.
namespace capsflow::app {

// Installs the handlers while it lives and restores the previous ones after.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The signal that asked to stop (SIGINT or SIGTERM), 0 if none.
  static int requested();
  static const char* name(int signal);  // "SIGINT", "SIGTERM"
  // Exit code of a run stopped by `signal`: 128 + its number (130, 143), the
  // shell's convention for "ended by that signal".
  static int exit_code(int signal) { return 128 + signal; }
};

}  // namespace capsflow::app
