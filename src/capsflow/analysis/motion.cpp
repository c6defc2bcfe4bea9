#include "capsflow/analysis/motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

namespace capsflow::analysis {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string fmt_num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// What the time series shows, in time order: a swing reversal (a local
// extremum of theta confirmed by a move of at least the threshold back) or a
// flip (theta passing -pi/2 - k pi downwards, confirmed likewise).
enum class EventKind { maximum, minimum, flip };

struct Event {
  EventKind kind;
  std::size_t index;  // row of the extremum, or the first row past the flip level
  double t;           // time of the extremum, or of the crossing (linear interpolation)
};

// Swing reversals by hysteresis (a zig-zag filter): the direction is known
// once theta has moved by h from its first value; an extremum counts when
// theta has then come back from it by h. Noise smaller than h never counts,
// and a monotone signal (tumbling) gives none.
std::vector<Event> swing_reversals(const std::vector<double>& t, const std::vector<double>& th, double h) {
  std::vector<Event> out;
  std::size_t i = 1;
  while (i < th.size() && std::abs(th[i] - th[0]) < h) ++i;
  if (i >= th.size()) return out;
  int dir = th[i] > th[0] ? 1 : -1;
  std::size_t ext = i;
  for (++i; i < th.size(); ++i) {
    if (dir > 0) {
      if (th[i] > th[ext]) ext = i;
      else if (th[i] < th[ext] - h) {
        out.push_back({EventKind::maximum, ext, t[ext]});
        dir = -1;
        ext = i;
      }
    } else {
      if (th[i] < th[ext]) ext = i;
      else if (th[i] > th[ext] + h) {
        out.push_back({EventKind::minimum, ext, t[ext]});
        dir = 1;
        ext = i;
      }
    }
  }
  return out;
}

// Flips: theta (unwrapped) in band b lies in (-pi/2 - b pi, pi/2 - b pi];
// a flip is confirmed when theta is h below the band's lower edge, which
// keeps noise about -pi/2 from counting twice. An upward return (h above the
// upper edge) moves the band back without counting.
std::vector<Event> flips(const std::vector<double>& t, const std::vector<double>& th, double h) {
  std::vector<Event> out;
  if (th.empty()) return out;
  long band = static_cast<long>(std::floor((pi / 2 - th[0]) / pi));
  for (std::size_t i = 1; i < th.size(); ++i) {
    const double lower = -pi / 2 - static_cast<double>(band) * pi;
    if (th[i] < lower - h) {
      std::size_t j = i;  // first row below the level since it was last above
      while (j > 0 && th[j - 1] < lower) --j;
      const double tc = j == 0 ? t[0] : t[j - 1] + (t[j] - t[j - 1]) * (th[j - 1] - lower) / (th[j - 1] - th[j]);
      out.push_back({EventKind::flip, i, tc});
      ++band;
    } else if (th[i] > lower + pi + h) {
      --band;
    }
  }
  return out;
}

// A run of events of one kind: swinging (extrema) or tumbling (flips).
struct Run {
  bool tumbling;
  std::vector<Event> events;
};

std::vector<Run> runs_of(const std::vector<Event>& events) {
  std::vector<Run> runs;
  for (const auto& e : events) {
    const bool tumbling = e.kind == EventKind::flip;
    if (runs.empty() || runs.back().tumbling != tumbling) runs.push_back({tumbling, {}});
    runs.back().events.push_back(e);
  }
  return runs;
}

// A swinging run with fewer than two reversals is not a swing (theta
// hesitating between flips); it is merged into the tumbling around it.
std::vector<Run> drop_short_swings(const std::vector<Run>& runs) {
  std::vector<Event> kept;
  for (const auto& r : runs)
    if (r.tumbling || r.events.size() >= 2) kept.insert(kept.end(), r.events.begin(), r.events.end());
  return runs_of(kept);
}

// An angle of the long axis (defined modulo pi) in (-pi/2, pi/2].
double wrap_axis_angle(double a) {
  a -= pi * std::round(a / pi);
  return a <= -pi / 2 ? a + pi : a;
}

// Trapezoidal time average of y over rows [i0, i1].
double time_average(const std::vector<double>& t, const std::vector<double>& y, std::size_t i0, std::size_t i1) {
  if (i1 <= i0) return y[i0];
  double s = 0;
  for (std::size_t i = i0; i < i1; ++i) s += 0.5 * (y[i] + y[i + 1]) * (t[i + 1] - t[i]);
  return s / (t[i1] - t[i0]);
}

struct SwingNumbers {
  double mean, amplitude, period;
  std::size_t i0, i1;  // rows spanning whole periods (first to last extremum of one kind)
};

// Mean over whole periods (first to last extremum of the kind that spans
// more of them), amplitude = mean half peak-to-peak of successive extrema,
// period = mean spacing of extrema of one kind. Needs >= 2 events.
SwingNumbers swing_numbers(const std::vector<double>& t, const std::vector<double>& th, const std::vector<Event>& ext) {
  double amp = 0;
  for (std::size_t k = 0; k + 1 < ext.size(); ++k) amp += 0.5 * std::abs(th[ext[k].index] - th[ext[k + 1].index]);
  amp /= static_cast<double>(ext.size() - 1);
  SwingNumbers n{nan, amp, nan, ext.front().index, ext.back().index};
  // Extrema 0, 2, 4, ... are of one kind, 1, 3, ... of the other; same-kind
  // extrema bound whole periods. Take the kind that spans more of them.
  const std::size_t periods_even = (ext.size() - 1) / 2, periods_odd = ext.size() >= 2 ? (ext.size() - 2) / 2 : 0;
  const std::size_t start = periods_odd > periods_even ? 1 : 0, periods = std::max(periods_even, periods_odd);
  if (periods >= 1) {
    const std::size_t end = start + 2 * periods;
    n.i0 = ext[start].index;
    n.i1 = ext[end].index;
    n.period = (ext[end].t - ext[start].t) / static_cast<double>(periods);
  } else {
    n.period = 2.0 * (ext[1].t - ext[0].t);  // only half a period seen
  }
  n.mean = wrap_axis_angle(time_average(t, th, n.i0, n.i1));
  return n;
}

// Tumbling period: time for theta to fall by pi; from the spacing of flips,
// or (a single flip) from the mean rate of fall over rows [i0, i1].
double tumbling_period(const std::vector<double>& t, const std::vector<double>& th, const std::vector<Event>& fl,
                       std::size_t i0, std::size_t i1) {
  if (fl.size() >= 2) return (fl.back().t - fl.front().t) / static_cast<double>(fl.size() - 1);
  const double fall = th[i0] - th[i1];
  return fall > 0 ? pi * (t[i1] - t[i0]) / fall : nan;
}

// Mean rate of psi = theta - phase over rows [i0, i1]: the membrane's
// rotation relative to the long axis, positive when it tank-treads in the
// shear's (clockwise) sense.
double tank_treading(const std::vector<double>& t, const std::vector<double>& th, const std::vector<double>& phase,
                     std::size_t i0, std::size_t i1) {
  if (phase.empty() || i1 <= i0 || t[i1] <= t[i0]) return nan;
  return ((th[i1] - phase[i1]) - (th[i0] - phase[i0])) / (t[i1] - t[i0]);
}

}  // namespace

const char* to_string(MotionRegime r) {
  switch (r) {
    case MotionRegime::steady: return "steady";
    case MotionRegime::swinging: return "swinging";
    case MotionRegime::tumbling: return "tumbling";
    case MotionRegime::intermittent: return "intermittent";
    case MotionRegime::transient: return "transient";
    case MotionRegime::undetermined: return "undetermined";
  }
  return "undetermined";
}

std::vector<double> unwrap_theta(const std::vector<double>& theta) {
  std::vector<double> out(theta.size());
  for (std::size_t i = 0; i < theta.size(); ++i) {
    if (i == 0) {
      out[0] = theta[0];
      continue;
    }
    double d = theta[i] - theta[i - 1];
    d -= pi * std::round(d / pi);  // the step modulo pi, in [-pi/2, pi/2]
    out[i] = out[i - 1] + d;
  }
  return out;
}

double noise_estimate(const std::vector<double>& y) {
  if (y.size() < 3) return 0;
  std::vector<double> d2(y.size() - 2);
  for (std::size_t i = 0; i + 2 < y.size(); ++i) d2[i] = std::abs(y[i + 2] - 2 * y[i + 1] + y[i]);
  auto mid = d2.begin() + static_cast<std::ptrdiff_t>(d2.size() / 2);
  std::nth_element(d2.begin(), mid, d2.end());
  return 1.4826 * *mid / std::sqrt(6.0);  // MAD of a normal variable -> its std
}

MotionResult classify_motion(const std::vector<double>& t_all, const std::vector<double>& theta_all,
                             const std::vector<double>& phase_all, const MotionOptions& opt) {
  MotionResult r;
  r.tank_treading_frequency = nan;
  r.mean_theta = r.swing_amplitude = r.period = nan;
  r.changed_at = nan;
  const bool has_phase = !phase_all.empty();
  if (t_all.size() != theta_all.size() || (has_phase && phase_all.size() != t_all.size())) {
    r.reason = "t, theta and phase have different lengths";
    return r;
  }
  if (t_all.size() < 2) {
    r.reason = "fewer than 2 rows; need at least " + std::to_string(opt.min_samples) + " after the transient";
    return r;
  }
  // Unwrap over the whole series (the start-up included), then drop the start-up.
  const std::vector<double> th_all = unwrap_theta(theta_all);
  const double t_from = t_all.front() + opt.discard_fraction * (t_all.back() - t_all.front());
  std::size_t first = 0;
  while (first < t_all.size() && t_all[first] < t_from) ++first;
  const std::vector<double> t(t_all.begin() + static_cast<std::ptrdiff_t>(first), t_all.end());
  const std::vector<double> th(th_all.begin() + static_cast<std::ptrdiff_t>(first), th_all.end());
  const std::vector<double> phase =
      has_phase ? std::vector<double>(phase_all.begin() + static_cast<std::ptrdiff_t>(first), phase_all.end())
                : std::vector<double>{};
  r.analysed_from = t.empty() ? t_from : t.front();
  if (static_cast<int>(t.size()) < opt.min_samples) {
    r.reason = "only " + std::to_string(t.size()) + " rows after discarding t < " + fmt_num(t_from) + "; need at least " +
               std::to_string(opt.min_samples) + " (write rows more often or run longer)";
    return r;
  }
  const std::size_t n = t.size() - 1;
  const double noise = noise_estimate(th);
  const double h = std::max(opt.swing_threshold, opt.noise_factor * noise);

  const auto ext = swing_reversals(t, th, h);
  const auto fl = flips(t, th, h);
  std::vector<Event> events = ext;
  events.insert(events.end(), fl.begin(), fl.end());
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  r.flips = static_cast<int>(fl.size());
  r.swings = static_cast<int>(ext.size());
  const auto runs = drop_short_swings(runs_of(events));
  const std::string counts = std::to_string(r.flips) + " flip(s), " + std::to_string(r.swings) + " swing reversal(s) for t >= " +
                             fmt_num(r.analysed_from) + " (threshold " + fmt_num(h) + " rad)";

  const auto [lo, hi] = std::minmax_element(th.begin(), th.end());
  if (runs.empty()) {
    // Steady once theta has settled: within the band over the analysed part,
    // or over its second half (a slow approach to the steady angle before).
    const double band = std::max(opt.steady_tolerance, opt.noise_factor * noise);
    std::size_t from = 0;
    if (*hi - *lo > band)
      while (from < n && t[from] < 0.5 * (t.front() + t.back())) ++from;
    const auto [lo2, hi2] = std::minmax_element(th.begin() + static_cast<std::ptrdiff_t>(from), th.end());
    if (*hi2 - *lo2 <= band && n - from + 1 >= static_cast<std::size_t>(std::max(2, opt.min_samples / 2))) {
      r.regime = MotionRegime::steady;
      r.mean_theta = wrap_axis_angle(time_average(t, th, from, n));
      r.swing_amplitude = 0.5 * (*hi2 - *lo2);
      r.period = nan;
      r.tank_treading_frequency = tank_treading(t, th, phase, from, n);
      r.reason = "theta stays within " + fmt_num(*hi2 - *lo2) + " rad (tolerance " + fmt_num(band) + ") for t >= " +
                 fmt_num(t[from]);
    } else {
      r.reason = "theta changes by " + fmt_num(*hi - *lo) + " rad with no swing reversal or flip (" + counts +
                 "): still relaxing; run longer (a swinging period needs 3 reversals, tumbling a fall of pi)";
    }
    return r;
  }

  // The extrema of every swinging run, for the cases that need them all.
  std::vector<Event> swing_ext;
  for (const auto& run : runs)
    if (!run.tumbling) swing_ext.insert(swing_ext.end(), run.events.begin(), run.events.end());
  const auto& last_run = runs.back();
  if (runs.size() == 1 && !last_run.tumbling) {
    if (swing_ext.size() < 3) {
      r.reason = counts + ": a swinging period needs at least 3 reversals; run longer";
      return r;
    }
    const auto s = swing_numbers(t, th, swing_ext);
    r.mean_theta = s.mean;
    r.swing_amplitude = s.amplitude;
    r.period = s.period;
    r.tank_treading_frequency = tank_treading(t, th, phase, s.i0, s.i1);
    if (s.mean <= 0) {
      r.reason = counts + ": theta oscillates about a negative mean " + fmt_num(s.mean) + " rad, which is not swinging";
      return r;
    }
    r.regime = MotionRegime::swinging;
    r.reason = counts;
    if (has_phase && !(r.tank_treading_frequency > 0))
      r.reason += "; note: the membrane does not tank-tread (theta - phase does not increase)";
    return r;
  }
  if (runs.size() == 1) {  // tumbling only
    if (th.front() - th.back() < pi) {
      r.reason = counts + ": theta fell by " + fmt_num(th.front() - th.back()) + " rad; tumbling needs a fall of pi; run longer";
      return r;
    }
    r.regime = MotionRegime::tumbling;
    r.period = tumbling_period(t, th, fl, 0, n);
    r.tank_treading_frequency = tank_treading(t, th, phase, 0, n);
    r.reason = counts;
    if (has_phase && std::isfinite(r.period) && r.tank_treading_frequency * r.period >= 2 * pi)
      r.reason += "; note: the membrane also turns by a full tank-treading turn per flip";
    return r;
  }
  // Swinging and tumbling both occur: the order and the end of the first stretch.
  r.sequence = runs.size() > 2 ? (runs.front().tumbling ? "tumbling <-> swinging" : "swinging <-> tumbling")
                               : (runs.front().tumbling ? "tumbling -> swinging" : "swinging -> tumbling");
  r.changed_at = runs.front().events.back().t;
  if (runs.size() == 2 && !runs.front().tumbling) {
    // Swinging first, then tumbling to the end: the transient of Fig. 11.
    const auto& sw = runs.front().events;
    const auto s = swing_numbers(t, th, sw);
    const std::size_t i0 = sw.back().index;
    r.regime = MotionRegime::transient;
    r.mean_theta = s.mean;
    r.swing_amplitude = s.amplitude;
    r.period = tumbling_period(t, th, last_run.events, i0, n);
    r.tank_treading_frequency = tank_treading(t, th, phase, s.i0, s.i1);
    r.reason = counts + ": swinging until t = " + fmt_num(sw.back().t) + ", then tumbling";
    return r;
  }
  if (runs.size() == 2) {
    // Tumbling first, then swinging to the end: the start-up; the swinging is the motion.
    const auto& sw = last_run.events;
    if (sw.size() < 3) {
      r.reason = counts + ": tumbling, then swinging from t = " + fmt_num(sw.front().t) +
                 " with fewer than 3 reversals; run longer";
      return r;
    }
    const auto s = swing_numbers(t, th, sw);
    r.regime = MotionRegime::swinging;
    r.mean_theta = s.mean;
    r.swing_amplitude = s.amplitude;
    r.period = s.period;
    r.tank_treading_frequency = tank_treading(t, th, phase, s.i0, s.i1);
    r.reason = counts + ": tumbling until t = " + fmt_num(runs.front().events.back().t) +
               " (start-up, not counted), swinging after";
    return r;
  }
  r.regime = MotionRegime::intermittent;
  // Swinging numbers per swinging stretch, averaged weighted by its duration.
  double weight = 0, mean = 0, amp = 0;
  for (const auto& run : runs)
    if (!run.tumbling) {
      const auto s = swing_numbers(t, th, run.events);
      const double w = std::max(t[s.i1] - t[s.i0], 1e-300);
      mean += w * s.mean;
      amp += w * s.amplitude;
      weight += w;
    }
  r.mean_theta = mean / weight;
  r.swing_amplitude = amp / weight;
  // Tumbling period from the bursts with at least two flips.
  double sum = 0;
  int count = 0;
  for (const auto& run : runs)
    if (run.tumbling && run.events.size() >= 2) {
      sum += run.events.back().t - run.events.front().t;
      count += static_cast<int>(run.events.size()) - 1;
    }
  r.period = count ? sum / count : nan;
  r.tank_treading_frequency = tank_treading(t, th, phase, 0, n);
  r.reason = counts + ": " + std::to_string(runs.size()) + " alternating swinging and tumbling stretches";
  return r;
}

}  // namespace capsflow::analysis
