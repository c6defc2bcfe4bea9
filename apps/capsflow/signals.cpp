#include "signals.hpp"

#include <csignal>

namespace capsflow::app {

namespace {

volatile std::sig_atomic_t stop_signal = 0;
struct sigaction previous_int {}, previous_term {};

// Async-signal-safe: only a sig_atomic_t store, or (second signal) the
// default action restored and the signal raised again.
extern "C" void on_stop_signal(int signal) {
  if (stop_signal != 0) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  stop_signal = signal;
}

}  // namespace

StopSignals::StopSignals() {
  stop_signal = 0;
  struct sigaction a {};
  a.sa_handler = on_stop_signal;
  sigemptyset(&a.sa_mask);
  a.sa_flags = SA_RESTART;  // interrupted writes resume: the loop finishes its step
  sigaction(SIGINT, &a, &previous_int);
  sigaction(SIGTERM, &a, &previous_term);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
}

int StopSignals::requested() { return stop_signal; }

const char* StopSignals::name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "signal";
}

}  // namespace capsflow::app
