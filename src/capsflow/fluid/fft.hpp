#pragma once
// Batched 2-D real FFTs over the periodic x-z planes of a field, all y-levels in one FFTW call.
//
// Forward: real field [level][i][k] (Nx x Nz per level) -> half spectrum [level][mode], with
// mode = ix*(Nz/2+1) + kz, unnormalised (FFTW convention, exponent -i). Inverse: half spectrum ->
// real field, also unnormalised (a forward then inverse multiplies by Nx*Nz). The inverse destroys
// its input (FFTW's c2r does).
//
// Plans are made once, here, with the planner flag chosen (measure: FFTW_MEASURE, fastest;
// estimate: FFTW_ESTIMATE, instant and reproducible across processes). Executing a plan is
// deterministic: same input, same plan, same thread count -> bitwise identical output. Arrays
// passed to forward/inverse must be 64-byte aligned (RealArray, and the solvers' spectral buffers).
#include <complex>
#include <cstddef>

namespace capsflow::fluid {

using Complex = std::complex<double>;

enum class Planning { estimate, measure };

class PlaneFft {
 public:
  PlaneFft(int nx, int nz, int levels, int threads, Planning planning);
  ~PlaneFft();
  PlaneFft(const PlaneFft&) = delete;
  PlaneFft& operator=(const PlaneFft&) = delete;

  void forward(const double* real, Complex* spectrum) const;
  void inverse(Complex* spectrum, double* real) const;

  int levels() const { return levels_; }
  std::size_t modes_per_level() const { return static_cast<std::size_t>(nx_) * (nz_ / 2 + 1); }

 private:
  int nx_, nz_, levels_;
  void* forward_plan_ = nullptr;
  void* inverse_plan_ = nullptr;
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
