#include "bifurcate_bisection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace capsflow::app {

namespace {

bool is_one_of(const std::string& outcome, const std::vector<std::string>& names) {
  return std::find(names.begin(), names.end(), outcome) != names.end();
}

// "reversing" or "reversing or rotation", for the messages.
std::string either(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : " or ") + names[i];
  return s;
}

}  // namespace

Bisection::Bisection(double low, double high, double tolerance, int max_evaluations, std::vector<std::string> below,
                     std::vector<std::string> above)
    : low_(low), high_(high), tol_(tolerance), max_eval_(max_evaluations), below_(std::move(below)), above_(std::move(above)) {
  if (!(low < high) || !(tolerance > 0)) stop(false, "needs low < high and a positive tolerance");
}

void Bisection::stop(bool converged, std::string why) {
  done_ = true;
  converged_ = converged;
  message_ = std::move(why);
}

std::vector<double> Bisection::queries() {
  if (done_ || !asked_.empty()) return {};
  std::vector<double> q;
  if (!low_outcome_) q.push_back(low_);
  if (!high_outcome_) q.push_back(high_);
  if (q.empty()) {
    if (high_ - low_ <= tol_) {
      stop(true, fmt::format("bracket [{}, {}] within the tolerance {}", low_, high_, tol_));
      return {};
    }
    if (evaluations() >= max_eval_) {
      stop(false, fmt::format("stopped after {} evaluations with the bracket [{}, {}]", evaluations(), low_, high_));
      return {};
    }
    q.push_back(0.5 * (low_ + high_));
  }
  asked_ = q;
  return q;
}

void Bisection::record(double y, const std::string& outcome) {
  const auto it = std::find(asked_.begin(), asked_.end(), y);
  if (it == asked_.end() || done_) return;
  asked_.erase(it);
  history_.emplace_back(y, outcome);
  if (y == low_ && !low_outcome_) {
    low_outcome_ = outcome;
    if (!is_one_of(outcome, below_))
      stop(false, fmt::format("the lower end y0 = {} gave {}, not {}: widen the bracket downwards", y, outcome,
                              either(below_)));
  } else if (y == high_ && !high_outcome_) {
    high_outcome_ = outcome;
    if (!is_one_of(outcome, above_))
      stop(false, fmt::format("the upper end y0 = {} gave {}, not {}: widen the bracket upwards", y, outcome,
                              either(above_)));
  } else if (is_one_of(outcome, below_)) {
    low_ = y;
  } else if (is_one_of(outcome, above_)) {
    high_ = y;
  } else {
    stop(false, fmt::format("y0 = {} gave {} (neither {} nor {}); no single threshold in [{}, {}]", y, outcome,
                            either(below_), either(above_), low_, high_));
  }
}

Bisection bisect(double low, double high, double tolerance, int max_evaluations,
                 const std::function<std::string(double)>& outcome) {
  Bisection b(low, high, tolerance, max_evaluations);
  for (auto q = b.queries(); !q.empty(); q = b.queries())
    for (double y : q) b.record(y, outcome(y));
  return b;
}

}  // namespace capsflow::app
