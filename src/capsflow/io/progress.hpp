#pragma once
// Progress of a long run: step, simulated time, steps per second and ETA.
// On a terminal one line is redrawn in place a few times per second; when
// stderr goes to a file or pipe, plain lines are written at a slow interval.
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

namespace capsflow::io {

class Progress {
 public:
  using Clock = std::function<double()>;  // monotonic seconds

  struct Options {
    bool terminal = false;            // redraw in place
    double terminal_interval = 0.5;   // [s] between redraws
    double log_interval = 60.0;       // [s] between plain lines
  };

  Progress(double t_start, double t_end, std::int64_t step_start, std::ostream& out, Options options,
           Clock clock = steady_seconds);

  // Prints when the interval has passed since the last print.
  void update(std::int64_t step, double t);
  // Prints the final state and ends the terminal line.
  void finish(std::int64_t step, double t);

  // "step 1200  t 3.42 / 10 (34.2%)  85.1 steps/s  ETA 1m17s"
  std::string line(std::int64_t step, double t) const;

  static double steady_seconds();

 private:
  void print(std::int64_t step, double t);

  double t_start_, t_end_;
  std::int64_t step_start_;
  std::ostream& out_;
  Options options_;
  Clock clock_;
  double wall_start_;
  double last_print_;
};

// Remaining wall time from progress so far; nullopt before any progress.
std::optional<double> eta_seconds(double t_start, double t_end, double t, double elapsed);
// "45s", "3m07s", "2h05m", "3d04h".
std::string format_duration(double seconds);
bool stderr_is_terminal();

}  // namespace capsflow::io
