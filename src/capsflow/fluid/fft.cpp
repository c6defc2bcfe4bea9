#include "capsflow/fluid/fft.hpp"

#include <fftw3.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>

#include "capsflow/core/error.hpp"

namespace capsflow::fluid {
namespace {

// The FFTW planner is not thread-safe and fftw_init_threads must run once.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

void init_threads_once() {
  static const bool ok = fftw_init_threads() != 0;
  if (!ok) throw NumericalError("FFTW: fftw_init_threads failed");
}

}  // namespace

PlaneFft::PlaneFft(int nx, int nz, int levels, int threads, Planning planning)
    : nx_(nx), nz_(nz), levels_(levels) {
  const std::size_t nreal = static_cast<std::size_t>(nx) * nz * levels;
  const std::size_t ncplx = modes_per_level() * levels;
  // Plan on scratch arrays: FFTW_MEASURE overwrites them while it times candidate algorithms.
  double* real = fftw_alloc_real(nreal);
  fftw_complex* cplx = fftw_alloc_complex(ncplx);
  if (real == nullptr || cplx == nullptr) throw std::bad_alloc();
  const int n[2] = {nx, nz};
  const unsigned flags = planning == Planning::measure ? FFTW_MEASURE : FFTW_ESTIMATE;
  {
    std::lock_guard<std::mutex> lock(planner_mutex());
    init_threads_once();
    fftw_plan_with_nthreads(threads < 1 ? 1 : threads);
    forward_plan_ = fftw_plan_many_dft_r2c(2, n, levels, real, nullptr, 1, nx * nz, cplx, nullptr, 1,
                                           static_cast<int>(modes_per_level()), flags);
    inverse_plan_ = fftw_plan_many_dft_c2r(2, n, levels, cplx, nullptr, 1, static_cast<int>(modes_per_level()),
                                           real, nullptr, 1, nx * nz, flags);
  }
  fftw_free(real);
  fftw_free(cplx);
  if (forward_plan_ == nullptr || inverse_plan_ == nullptr) throw NumericalError("FFTW: could not create plans");
}

PlaneFft::~PlaneFft() {
  std::lock_guard<std::mutex> lock(planner_mutex());
  if (forward_plan_ != nullptr) fftw_destroy_plan(static_cast<fftw_plan>(forward_plan_));
  if (inverse_plan_ != nullptr) fftw_destroy_plan(static_cast<fftw_plan>(inverse_plan_));
}

void PlaneFft::forward(const double* real, Complex* spectrum) const {
  // The new-array execute interface: FFTW does not write to the real input of an r2c plan.
  fftw_execute_dft_r2c(static_cast<fftw_plan>(forward_plan_), const_cast<double*>(real),
                       reinterpret_cast<fftw_complex*>(spectrum));
}

void PlaneFft::inverse(Complex* spectrum, double* real) const {
  fftw_execute_dft_c2r(static_cast<fftw_plan>(inverse_plan_), reinterpret_cast<fftw_complex*>(spectrum), real);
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
