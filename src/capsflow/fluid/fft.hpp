#pragma once
// 2-D real FFTs over the periodic x-z planes of a field, one y-level at a time.
//
// Forward: real field [level][i][k] (Nx x Nz per level) -> half spectrum [level][mode], with
// mode = ix*(Nz/2+1) + kz, unnormalised (FFTW convention, exponent -i). Inverse: half spectrum ->
// real field, also unnormalised (a forward then inverse multiplies by Nx*Nz). The inverse destroys
// its input (FFTW's c2r does).
//
// Every level is transformed by a one-level, one-thread plan (FFTW's new-array execute at the
// level's address), not by one batched plan that FFTW threads itself. Why: a solver can then share
// the levels among the threads of its own parallel region (forward_levels / inverse_levels) and
// put the transforms, the per-mode solves and the transforms back into one region with two
// barriers, instead of one region per transform; with threads that sleep while they wait (capsflow's
// default, apps/capsflow/wait_policy.hpp) each region costs a wake-up of 65-160 us on this VM
// (docs/performance.md). A level's arithmetic is also the same whichever thread does it, so the
// transforms give bitwise the same result for any thread count. Looping a one-level plan is as fast
// as the batched plan at 64 x 64 (0.57 against 0.62 ms for 64 levels, r2c, 1 thread) and gives the
// same bits. FFTW requires the arrays of a new-array execute to have the alignment of the planning
// arrays: levels whose offsets differ modulo 64 bytes (odd Nx Nz) get plans of their own.
//
// Plans are made once, here, with the planner flag chosen (measure: FFTW_MEASURE, fastest;
// estimate: FFTW_ESTIMATE, instant and reproducible across processes). Executing a plan is
// deterministic: same input, same plan -> bitwise identical output. Arrays passed here must be
// 64-byte aligned (RealArray, and the solvers' spectral buffers).
#include <complex>
#include <cstddef>
#include <mutex>
#include <vector>

#include "capsflow/core/thread_share.hpp"

namespace capsflow::fluid {

using Complex = std::complex<double>;

enum class Planning { estimate, measure };

// The FFTW planner is not thread-safe (executing plans is): every plan of capsflow, serial or
// MPI, is made and destroyed under this lock.
std::mutex& fftw_planner_mutex();

class PlaneFft {
 public:
  PlaneFft(int nx, int nz, int levels, int threads, Planning planning);
  ~PlaneFft();
  PlaneFft(const PlaneFft&) = delete;
  PlaneFft& operator=(const PlaneFft&) = delete;

  // All levels, shared among `threads` threads (a region of its own; one thread when called
  // inside another parallel region).
  void forward(const double* real, Complex* spectrum) const;
  void inverse(Complex* spectrum, double* real) const;
  // Levels [l0, l1) on the calling thread: for a caller that shares the levels out itself.
  // `real` and `spectrum` are the whole fields (level 0 first).
  void forward_levels(const double* real, Complex* spectrum, int l0, int l1) const;
  void inverse_levels(Complex* spectrum, double* real, int l0, int l1) const;

  int levels() const { return levels_; }
  std::size_t modes_per_level() const { return static_cast<std::size_t>(nx_) * (nz_ / 2 + 1); }
  std::size_t points_per_level() const { return static_cast<std::size_t>(nx_) * nz_; }

 private:
  int nx_, nz_, levels_, threads_;
  std::vector<void*> forward_plans_, inverse_plans_;  // one per alignment class of the level offsets
  std::vector<int> plan_of_level_;
};

// Complex buffer aligned for FFTW, allocated once; n complex numbers.
class SpectralArray {
 public:
  SpectralArray() = default;
  explicit SpectralArray(std::size_t n);
  ~SpectralArray();
  SpectralArray(const SpectralArray&) = delete;
  SpectralArray& operator=(const SpectralArray&) = delete;
  SpectralArray(SpectralArray&& o) noexcept : data_(o.data_), n_(o.n_) { o.data_ = nullptr; o.n_ = 0; }
  SpectralArray& operator=(SpectralArray&& o) noexcept;
  Complex* data() { return data_; }
  const Complex* data() const { return data_; }
  std::size_t size() const { return n_; }
  Complex& operator[](std::size_t i) { return data_[i]; }
  const Complex& operator[](std::size_t i) const { return data_[i]; }

 private:
  Complex* data_ = nullptr;
  std::size_t n_ = 0;
};

}  // namespace capsflow::fluid
