#pragma once
// Classification of one capsule's motion in the shear u = (y, 0, 0) from its
// time series: the inclination theta(t) of the long axis in the shear plane
// and, when known, the tank-treading phase of a membrane marker. The regimes
// are those of Le & Tan 2014 (Figs. 10, 11): swinging, tumbling,
// intermittent (both alternate), transient (swinging, then tumbling), plus
// steady tank-treading (a sphere: theta constant). Criteria in
// docs/analysis.md ("Motion"); every threshold is an option below.
//
// Units: t in 1/shear rate (t is the shear strain), angles in rad,
// period in 1/shear rate, tank-treading frequency in rad per unit of shear
// strain (angular velocity in units of the shear rate).
#include <string>
#include <vector>

namespace capsflow::analysis {

enum class MotionRegime { steady, swinging, tumbling, intermittent, transient, undetermined };

const char* to_string(MotionRegime);

struct MotionOptions {
  // Rows with t < t_start + discard_fraction * (t_end - t_start) are left out:
  // the start-up from the initial shape and orientation.
  double discard_fraction = 0.2;
  // Smallest rise or fall of theta [rad] that counts as a swing reversal; it
  // is raised to noise_factor times the noise estimated from the signal.
  double swing_threshold = 0.02;
  double noise_factor = 8.0;
  // A steady capsule's theta stays within this band [rad] (also raised by
  // the noise) over the analysed part.
  double steady_tolerance = 0.02;
  // Fewest rows in the analysed part before anything is decided.
  int min_samples = 10;
};

struct MotionResult {
  MotionRegime regime = MotionRegime::undetermined;
  double mean_theta = 0;               // [rad] time average over whole swinging periods (steady: the mean)
  double swing_amplitude = 0;          // [rad] half the peak-to-peak swing; 0 when steady or tumbling
  double period = 0;                   // [1/shear rate] swinging period, or tumbling period (theta falls by pi)
  double tank_treading_frequency = 0;  // [rad per unit shear strain] mean rate of (theta - phase); NaN without phase
  int flips = 0;                       // times theta passed -pi/2 downwards (tumbling flips)
  int swings = 0;                      // swing reversals (a local minimum or maximum of theta)
  double analysed_from = 0;            // [1/shear rate] first time analysed
  // When the motion changes between swinging and tumbling in the analysed part: the order seen,
  // "swinging -> tumbling" (transient), "tumbling -> swinging" (a start-up, then the swinging that
  // is the regime) or "swinging <-> tumbling" / "tumbling <-> swinging" (intermittent, its first
  // stretch first), and
  // the time of the first change: the last event (swing reversal or flip) of the first stretch.
  // Empty and NaN for a single regime.
  std::string sequence;
  double changed_at = 0;               // [1/shear rate]
  std::string reason;                  // why: the evidence, or what is missing when undetermined
};

// theta in (-pi/2, pi/2] made continuous: jumps by about pi (the axis of a
// tumbling cell passing -pi/2) are removed. Needs |change| < pi/2 per row.
std::vector<double> unwrap_theta(const std::vector<double>& theta);

// Noise standard deviation of a sampled smooth signal, estimated from the
// median absolute second difference (white noise of std s gives second
// differences of std sqrt(6) s; a smooth, well-sampled signal adds little).
double noise_estimate(const std::vector<double>& signal);

// `phase` may be empty (then tank_treading_frequency is NaN); otherwise it
// has one value per row: the unwrapped marker angle [rad], counter-clockwise
// positive, which decreases while the membrane tank-treads.
MotionResult classify_motion(const std::vector<double>& t, const std::vector<double>& theta,
                             const std::vector<double>& phase = {}, const MotionOptions& options = {});

}  // namespace capsflow::analysis
