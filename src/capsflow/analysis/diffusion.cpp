#include "capsflow/analysis/diffusion.hpp"

#include "capsflow/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace capsflow::analysis {

void unwrap_periodic(Trajectories& traj, double Lx, double Lz) {
  for (std::size_t k = 1; k < traj.t.size(); ++k)
    for (std::size_t c = 0; c < traj.capsules(); ++c) {
      const Vec3& prev = traj.x[k - 1][c];
      Vec3& now = traj.x[k][c];
      now.x -= Lx * std::round((now.x - prev.x) / Lx);
      now.z -= Lz * std::round((now.z - prev.z) / Lz);
    }
}

VarianceSeries displacement_variance(const Trajectories& traj, double t_ref, const std::vector<std::size_t>& members) {
  VarianceSeries out;
  const auto first = std::lower_bound(traj.t.begin(), traj.t.end(), t_ref - 1e-9 * std::max(1.0, std::abs(t_ref)));
  if (first == traj.t.end()) return out;
  const std::size_t k0 = static_cast<std::size_t>(first - traj.t.begin());
  std::vector<std::size_t> all;
  if (members.empty())
    for (std::size_t c = 0; c < traj.capsules(); ++c) all.push_back(c);
  const auto& who = members.empty() ? all : members;
  const double n = static_cast<double>(who.size());
  for (std::size_t k = k0; k < traj.t.size(); ++k) {
    Vec3 sum{}, sum2{};
    for (std::size_t c : who) {
      const Vec3 d = traj.x[k][c] - traj.x[k0][c];
      sum += d;
      sum2 += Vec3{d.x * d.x, d.y * d.y, d.z * d.z};
    }
    const Vec3 mean = sum / n;
    // Clipped at 0: rounding can make a zero variance slightly negative.
    out.sigma2.push_back({std::max(0.0, sum2.x / n - mean.x * mean.x), std::max(0.0, sum2.y / n - mean.y * mean.y),
                          std::max(0.0, sum2.z / n - mean.z * mean.z)});
    out.t.push_back(traj.t[k]);
    out.lag.push_back(traj.t[k] - traj.t[k0]);
  }
  return out;
}

namespace {

struct Line {
  double slope = std::numeric_limits<double>::quiet_NaN(), intercept = 0;
  int points = 0;
};

// Ordinary least squares y = slope x + intercept.
Line least_squares(const std::vector<double>& x, const std::vector<double>& y) {
  Line l;
  l.points = static_cast<int>(x.size());
  if (x.size() < 2) return l;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(x.size());
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (sxx == 0) return l;
  l.slope = sxy / sxx;
  l.intercept = my - l.slope * mx;
  return l;
}

}  // namespace

PowerLaw fit_power_law(const std::vector<double>& lag, const std::vector<double>& sigma2, double lo, double hi) {
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < lag.size(); ++i)
    if (lag[i] >= lo && lag[i] <= hi && lag[i] > 0 && sigma2[i] > 0) {
      lx.push_back(std::log(lag[i]));
      ly.push_back(std::log(sigma2[i]));
    }
  const Line l = least_squares(lx, ly);
  return {l.slope, std::exp(l.intercept), l.points};
}

Linear fit_linear(const std::vector<double>& lag, const std::vector<double>& sigma2, double lo, double hi) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < lag.size(); ++i)
    if (lag[i] >= lo && lag[i] <= hi) {
      x.push_back(lag[i]);
      y.push_back(sigma2[i]);
    }
  const Line l = least_squares(x, y);
  return {0.5 * l.slope, l.intercept, l.points};
}

namespace {

std::vector<double> component(const std::vector<Vec3>& v, int i) {
  std::vector<double> out;
  for (const auto& p : v) out.push_back(p[i]);
  return out;
}

double percentile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

DiffusionResult analyse_diffusion(const Trajectories& traj, const DiffusionOptions& opt) {
  if (traj.capsules() < 2) throw UnsupportedError("diffusion needs at least 2 capsules (eq. 4.1 is a variance over capsules)");
  DiffusionResult res;
  res.capsules = traj.capsules();
  res.series = displacement_variance(traj, opt.t_ref);
  if (res.series.t.size() < 3)
    throw UnsupportedError("fewer than 3 outputs at or after the reference time; choose an earlier --reference-time");
  res.t_ref = res.series.t.front();
  const auto& lag = res.series.lag;
  const auto in_window = [&](double lo, double hi) {
    return static_cast<int>(std::count_if(lag.begin(), lag.end(), [&](double l) { return l >= lo && l <= hi && l > 0; }));
  };
  res.window_lo = opt.window_lo;
  res.window_hi = opt.window_hi;
  if (in_window(res.window_lo, res.window_hi) < 3) {
    res.window_note = "the asked window [" + std::to_string(opt.window_lo) + ", " + std::to_string(opt.window_hi) +
                      "] holds fewer than 3 outputs; fitted over the last decade of lags instead";
    res.window_hi = lag.back();
    res.window_lo = lag.back() / 10;
  }
  res.window_points = in_window(res.window_lo, res.window_hi);

  // One estimate of alpha and D per direction from a variance series.
  const auto fit = [&](const VarianceSeries& s, int i, double& alpha, double& D) {
    const auto s2 = component(s.sigma2, i);
    alpha = fit_power_law(s.lag, s2, res.window_lo, res.window_hi).alpha;
    D = fit_linear(s.lag, s2, res.window_lo, res.window_hi).D;
  };
  DirectionResult* dirs[3] = {&res.x, &res.y, &res.z};
  for (int i = 0; i < 3; ++i) fit(res.series, i, dirs[i]->alpha.value, dirs[i]->D.value);

  // Bootstrap over capsules: the spread of the estimates when the suspension
  // is replaced by a resample of its own cells. Capsules are correlated
  // through the flow, so this is a lower bound on the true uncertainty.
  res.bootstrap = opt.bootstrap;
  std::mt19937_64 rng(opt.seed);
  const std::uint64_t n = traj.capsules();
  std::vector<double> alphas[3], Ds[3];
  std::vector<std::size_t> members(n);
  for (int b = 0; b < opt.bootstrap; ++b) {
    for (auto& m : members) m = static_cast<std::size_t>(rng() % n);  // bias below n / 2^64
    const VarianceSeries s = displacement_variance(traj, opt.t_ref, members);
    for (int i = 0; i < 3; ++i) {
      double a = 0, D = 0;
      fit(s, i, a, D);
      alphas[i].push_back(a);
      Ds[i].push_back(D);
    }
  }
  for (int i = 0; i < 3; ++i) {
    dirs[i]->alpha.lo = percentile(alphas[i], 0.025);
    dirs[i]->alpha.hi = percentile(alphas[i], 0.975);
    dirs[i]->D.lo = percentile(Ds[i], 0.025);
    dirs[i]->D.hi = percentile(Ds[i], 0.975);
  }
  return res;
}

}  // namespace capsflow::analysis
