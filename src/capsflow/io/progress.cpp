#include "capsflow/io/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace capsflow::io {

std::optional<double> eta_seconds(double t_start, double t_end, double t, double elapsed) {
  const double done = t - t_start;
  if (!(done > 0.0) || !(elapsed > 0.0)) return std::nullopt;
  return elapsed * std::max(0.0, t_end - t) / done;  // assumes a steady rate per unit of simulated time
}

std::string format_duration(double seconds) {
  const auto s = static_cast<std::int64_t>(std::llround(std::max(0.0, seconds)));
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  if (s < 86400) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
  return fmt::format("{}d{:02}h", s / 86400, (s % 86400) / 3600);
}

bool stderr_is_terminal() { return isatty(fileno(stderr)) == 1; }

double Progress::steady_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

Progress::Progress(double t_start, double t_end, std::int64_t step_start, std::ostream& out, Options options,
                   Clock clock)
    : t_start_(t_start),
      t_end_(t_end),
      step_start_(step_start),
      out_(out),
      options_(options),
      clock_(std::move(clock)),
      wall_start_(clock_()),
      last_print_(wall_start_) {}

std::string Progress::line(std::int64_t step, double t) const {
  const double elapsed = clock_() - wall_start_;
  const double span = t_end_ - t_start_;
  const double percent = span > 0 ? 100.0 * (t - t_start_) / span : 100.0;
  std::string s = fmt::format("step {}  t {:.4g} / {:.4g} ({:.1f}%)", step, t, t_end_, percent);
  if (elapsed > 0 && step > step_start_)
    s += fmt::format("  {:.3g} steps/s", static_cast<double>(step - step_start_) / elapsed);
  if (auto eta = eta_seconds(t_start_, t_end_, t, elapsed)) s += "  ETA " + format_duration(*eta);
  return s;
}

void Progress::print(std::int64_t step, double t) {
  if (options_.terminal) out_ << '\r' << line(step, t) << "\x1b[K" << std::flush;
  else out_ << line(step, t) << '\n' << std::flush;
  last_print_ = clock_();
}

void Progress::update(std::int64_t step, double t) {
  const double interval = options_.terminal ? options_.terminal_interval : options_.log_interval;
  if (clock_() - last_print_ >= interval) print(step, t);
}

void Progress::finish(std::int64_t step, double t) {
  print(step, t);
  if (options_.terminal) out_ << '\n' << std::flush;
}

}  // namespace capsflow::io
