#pragma once
// Hydrodynamic (shear-induced) diffusion of a suspension from its centroid
// trajectories (the paper's section 4.3, Figs. 19-20).
//
// Axes: ours are x flow, y wall-normal (walls at y = +-Ly/2), z vorticity.
// The paper's are x flow, y vorticity, z shear gradient (wall-normal), so
// its sigma_y^2, alpha_y, D_yy are our z components and its sigma_z^2,
// alpha_z our y components (docs/suspension.md).
//
// Eq. 4.1: sigma_i^2(t) = (<(Delta x_i)^2> - <Delta x_i>^2) / a^2, with Delta x_i
// the displacement of a capsule along i since the reference time t_ref and
// <> the mean over all capsules at time t: the variance over capsules, which
// removes the mean drift. Lengths are in a, so the /a^2 is implicit.
#include <cstdint>
#include <string>
#include <vector>

#include "capsflow/core/vec3.hpp"

namespace capsflow::analysis {

// Centroids of every capsule at each output time.
struct Trajectories {
  std::vector<double> t;              // [1/shear rate], increasing
  std::vector<std::vector<Vec3>> x;   // x[k][c]: centroid of capsule c at t[k] [a]
  std::size_t capsules() const { return x.empty() ? 0 : x.front().size(); }
};

// Makes trajectories continuous across the periodic x and z boundaries: a
// step between two outputs longer than half the box is a jump through the
// boundary and is shortened by a whole period. Trajectories that are
// already continuous (capsflow keeps markers unwrapped) are left unchanged;
// the outputs must be dense enough that no capsule moves L/2 between two.
void unwrap_periodic(Trajectories& traj, double Lx, double Lz);

struct VarianceSeries {
  std::vector<double> t;       // [1/shear rate], t >= t_ref
  std::vector<double> lag;     // t - t_ref [1/shear rate]
  std::vector<Vec3> sigma2;    // eq. 4.1 per direction [a^2]
};

// Eq. 4.1 from the first output at or after t_ref (which becomes t_ref).
// `members` selects capsules (with repetition, for the bootstrap); empty: all.
VarianceSeries displacement_variance(const Trajectories& traj, double t_ref,
                                     const std::vector<std::size_t>& members = {});

struct PowerLaw {
  double alpha = 0;      // sigma^2 ~ lag^alpha
  double prefactor = 0;  // sigma^2 = prefactor lag^alpha [a^2]
  int points = 0;
};
// Least squares of log sigma^2 against log lag over lag in [lo, hi] (points
// with sigma^2 > 0). points < 2: no fit (alpha NaN).
PowerLaw fit_power_law(const std::vector<double>& lag, const std::vector<double>& sigma2, double lo, double hi);

struct Linear {
  double D = 0;          // sigma^2 = 2 D lag + c [a^2 shear rate]
  double intercept = 0;  // c [a^2]
  int points = 0;
};
// Least squares of sigma^2 against lag over lag in [lo, hi]; D = slope / 2.
Linear fit_linear(const std::vector<double>& lag, const std::vector<double>& sigma2, double lo, double hi);

struct Estimate {
  double value = 0;
  double lo = 0, hi = 0;  // 95 % bootstrap interval (2.5 and 97.5 percentiles)
};

struct DirectionResult {
  Estimate alpha, D;  // D [a^2 shear rate]
};

struct DiffusionResult {
  double t_ref = 0;                  // reference time actually used
  double window_lo = 0, window_hi = 0;  // lag window of the fits
  int window_points = 0;
  std::string window_note;           // set when the asked window had too few points
  std::size_t capsules = 0;
  int bootstrap = 0;
  VarianceSeries series;
  DirectionResult x, y, z;
};

struct DiffusionOptions {
  double t_ref = 10;                // the paper's reference time
  double window_lo = 100, window_hi = 1000;  // the paper's fit range, in lag
  int bootstrap = 1000;             // resamples of the capsules for the intervals
  std::uint64_t seed = 1;
};

// sigma^2 per direction, alpha and D per direction with 95 % intervals from
// a bootstrap over capsules (resample the N capsules with replacement, redo
// eq. 4.1 and both fits). A window with fewer than 3 outputs falls back to
// the last decade of lags [lag_max / 10, lag_max] and says so in window_note.
DiffusionResult analyse_diffusion(const Trajectories& traj, const DiffusionOptions& options);

}  // namespace capsflow::analysis
