#include "capsflow/fluid/fft.hpp"

#include <fftw3.h>

#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>

#include "capsflow/core/error.hpp"

namespace capsflow::fluid {
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

namespace {

// The alignment class of level l: its byte offsets modulo 64 in the real and the complex array.
// Arrays are 64-byte aligned (fft.hpp), so this is the level's fftw_alignment_of, or finer.
std::size_t alignment_class(std::size_t level, std::size_t real_bytes, std::size_t complex_bytes) {
  return ((level * real_bytes) % 64) * 64 + (level * complex_bytes) % 64;
}

}  // namespace

PlaneFft::PlaneFft(int nx, int nz, int levels, int threads, Planning planning)
    : nx_(nx), nz_(nz), levels_(levels), threads_(threads < 1 ? 1 : threads) {
  if (levels <= 0) return;  // an MPI rank that holds no levels (slab.hpp) transforms nothing
  const std::size_t real_bytes = points_per_level() * sizeof(double), complex_bytes = modes_per_level() * sizeof(Complex);
  // The classes repeat with a period of at most 8 levels (8-byte steps modulo 64).
  const std::size_t scratch_levels = std::min<std::size_t>(static_cast<std::size_t>(levels), 8);
  // Plan on scratch arrays: FFTW_MEASURE overwrites them while it times candidate algorithms.
  double* real = fftw_alloc_real(points_per_level() * scratch_levels);
  fftw_complex* cplx = fftw_alloc_complex(modes_per_level() * scratch_levels);
  if (real == nullptr || cplx == nullptr) throw std::bad_alloc();
  const int n[2] = {nx, nz};
  const unsigned flags = planning == Planning::measure ? FFTW_MEASURE : FFTW_ESTIMATE;
  std::vector<std::size_t> classes;
  bool failed = false;
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    for (std::size_t l = 0; l < static_cast<std::size_t>(levels); ++l) {
      const std::size_t key = alignment_class(l, real_bytes, complex_bytes);
      const auto found = std::find(classes.begin(), classes.end(), key);
      if (found != classes.end()) {
        plan_of_level_.push_back(static_cast<int>(found - classes.begin()));
        continue;
      }
      // First level of a new class: plan at its offset, l < 8, inside the scratch arrays.
      double* r = real + l * points_per_level();
      fftw_complex* c = cplx + l * modes_per_level();
      forward_plans_.push_back(fftw_plan_many_dft_r2c(2, n, 1, r, nullptr, 1, nx * nz, c, nullptr, 1,
                                                      static_cast<int>(modes_per_level()), flags));
      inverse_plans_.push_back(fftw_plan_many_dft_c2r(2, n, 1, c, nullptr, 1, static_cast<int>(modes_per_level()), r,
                                                      nullptr, 1, nx * nz, flags));
      failed = failed || forward_plans_.back() == nullptr || inverse_plans_.back() == nullptr;
      plan_of_level_.push_back(static_cast<int>(classes.size()));
      classes.push_back(key);
    }
  }
  fftw_free(real);
  fftw_free(cplx);
  if (failed) throw NumericalError("FFTW: could not create plans");
}

PlaneFft::~PlaneFft() {
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  for (void* p : forward_plans_)
    if (p != nullptr) fftw_destroy_plan(static_cast<fftw_plan>(p));
  for (void* p : inverse_plans_)
    if (p != nullptr) fftw_destroy_plan(static_cast<fftw_plan>(p));
}

void PlaneFft::forward_levels(const double* real, Complex* spectrum, int l0, int l1) const {
  for (int l = l0; l < l1; ++l)
    // The new-array execute interface: FFTW does not write to the real input of an r2c plan.
    fftw_execute_dft_r2c(static_cast<fftw_plan>(forward_plans_[plan_of_level_[l]]),
                         const_cast<double*>(real) + l * points_per_level(),
                         reinterpret_cast<fftw_complex*>(spectrum + l * modes_per_level()));
}

void PlaneFft::inverse_levels(Complex* spectrum, double* real, int l0, int l1) const {
  for (int l = l0; l < l1; ++l)
    fftw_execute_dft_c2r(static_cast<fftw_plan>(inverse_plans_[plan_of_level_[l]]),
                         reinterpret_cast<fftw_complex*>(spectrum + l * modes_per_level()),
                         real + l * points_per_level());
}

void PlaneFft::forward(const double* real, Complex* spectrum) const {
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const ItemRange r = thread_share(levels_, omp_get_thread_num(), omp_get_num_threads());
    forward_levels(real, spectrum, r.begin, r.end);
  }
}

void PlaneFft::inverse(Complex* spectrum, double* real) const {
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const ItemRange r = thread_share(levels_, omp_get_thread_num(), omp_get_num_threads());
    inverse_levels(spectrum, real, r.begin, r.end);
  }
}

SpectralArray::SpectralArray(std::size_t n) : n_(n) {
  data_ = reinterpret_cast<Complex*>(fftw_alloc_complex(n == 0 ? 1 : n));
  if (data_ == nullptr) throw std::bad_alloc();
  std::memset(static_cast<void*>(data_), 0, sizeof(Complex) * (n == 0 ? 1 : n));
}

SpectralArray::~SpectralArray() {
  if (data_ != nullptr) fftw_free(data_);
}

SpectralArray& SpectralArray::operator=(SpectralArray&& o) noexcept {
  if (this != &o) {
    if (data_ != nullptr) fftw_free(data_);
    data_ = o.data_;
    n_ = o.n_;
    o.data_ = nullptr;
    o.n_ = 0;
  }
  return *this;
}

}  // namespace capsflow::fluid
