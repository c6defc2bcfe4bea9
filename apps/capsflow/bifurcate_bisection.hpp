#pragma once
// Bisection for the critical initial offset y0c of a capsule pair: below it
// the pair reverses, above it the pair crosses (Le & Tan 2014, Figs. 14, 17).
// Which outcomes count as "below" and "above" is a parameter: tumbling red
// cells also orbit each other (`rotation`, the paper's Fig. 15 at y0 = 0.3 a)
// between the reversing and the crossing offsets; the paper's Fig. 17 counts
// such an orbit with the crossings (y0c is then the upper edge of reversing).
// Kept apart from the runs: it only asks for outcomes at offsets and is
// told them, so it is tested on a stub outcome function, and the runner can
// evaluate several channel heights at once.
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace capsflow::app {

class Bisection {
 public:
  // [low, high]: low expected to give one of `below` (reversing), high one
  // of `above` (crossing); stop when high - low <= tolerance or after
  // max_evaluations. An outcome in neither list stops the search.
  Bisection(double low, double high, double tolerance, int max_evaluations,
            std::vector<std::string> below = {"reversing"}, std::vector<std::string> above = {"crossing"});

  // The offsets to evaluate now (both ends first, then one midpoint at a
  // time); empty while waiting for outcomes, or when done.
  std::vector<double> queries();
  void record(double y, const std::string& outcome);

  bool done() const { return done_; }
  bool converged() const { return converged_; }
  double low() const { return low_; }
  double high() const { return high_; }
  double critical() const { return 0.5 * (low_ + high_); }  // y0c estimate, +- (high - low)/2
  int evaluations() const { return static_cast<int>(history_.size()); }
  const std::string& message() const { return message_; }  // why it stopped
  const std::vector<std::pair<double, std::string>>& history() const { return history_; }

 private:
  void stop(bool converged, std::string why);
  double low_, high_, tol_;
  int max_eval_;
  std::vector<std::string> below_, above_;
  std::optional<std::string> low_outcome_, high_outcome_;
  std::vector<double> asked_;  // queried, outcome not recorded yet
  std::vector<std::pair<double, std::string>> history_;
  bool done_ = false, converged_ = false;
  std::string message_;
};

// Runs a bisection to the end, asking `outcome` synchronously.
Bisection bisect(double low, double high, double tolerance, int max_evaluations,
                 const std::function<std::string(double)>& outcome);

}  // namespace capsflow::app
