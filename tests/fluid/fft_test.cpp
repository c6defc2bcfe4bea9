// Catches: a wrong spectral layout (mode = ix*(Nz/2+1) + kz per y-level), a wrong sign convention
// (the solvers' symbols assume FFTW's e^{-i k x}), a wrong batch stride between y-levels, and
// forward/inverse not being inverse up to the factor Nx*Nz, for odd and even sizes and 2 threads.
#include "capsflow/fluid/fft.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "capsflow/fluid/grid.hpp"

using namespace capsflow::fluid;

TEST(PlaneFft, SingleModeLandsAtItsIndexWithFftwSign) {
  const int nx = 6, nz = 5, levels = 3;
  PlaneFft f(nx, nz, levels, 2, Planning::estimate);
  RealArray a(static_cast<std::size_t>(nx) * nz * levels);
  // level l holds (l+1) cos(2 pi (2 i/nx + 1 k/nz)) = (l+1) Re e^{+i(...)}: coefficient (l+1) nx nz / 2 at (ix=2,kz=1).
  for (int l = 0; l < levels; ++l)
    for (int i = 0; i < nx; ++i)
      for (int k = 0; k < nz; ++k)
        a[(l * nx + i) * nz + k] = (l + 1) * std::cos(2 * std::numbers::pi * (2.0 * i / nx + 1.0 * k / nz));
  const std::size_t M = f.modes_per_level();
  ASSERT_EQ(M, 6u * 3u);
  SpectralArray s(M * levels);
  f.forward(a.data(), s.data());
  for (int l = 0; l < levels; ++l)
    for (std::size_t q = 0; q < M; ++q) {
      const double expect = (q == 2 * 3 + 1) ? (l + 1) * nx * nz / 2.0 : 0.0;
      EXPECT_NEAR(s[l * M + q].real(), expect, 1e-12) << "level " << l << " mode " << q;
      EXPECT_NEAR(s[l * M + q].imag(), 0.0, 1e-12);
    }
  // A shift by one cell in x multiplies the mode by e^{-i 2 pi ix/nx} (the sign the symbols use).
  RealArray b(a.size());
  for (int l = 0; l < levels; ++l)
    for (int i = 0; i < nx; ++i)
      for (int k = 0; k < nz; ++k) b[(l * nx + i) * nz + k] = a[(l * nx + (i + nx - 1) % nx) * nz + k];
  SpectralArray t(M * levels);
  f.forward(b.data(), t.data());
  const std::complex<double> ratio = t[7] / s[7];
  EXPECT_NEAR(std::abs(ratio - std::exp(std::complex<double>(0, -2 * std::numbers::pi * 2 / nx))), 0.0, 1e-12);
}

TEST(PlaneFft, InverseUndoesForwardUpToNxNz) {
  for (auto [nx, nz] : {std::pair{8, 6}, {9, 7}, {12, 10}}) {
    const int levels = 4;
    PlaneFft f(nx, nz, levels, 2, Planning::estimate);
    RealArray a(static_cast<std::size_t>(nx) * nz * levels), b(a.size());
    for (std::size_t q = 0; q < a.size(); ++q) a[q] = std::sin(0.37 * q) + 0.1 * static_cast<double>(q % 7);
    SpectralArray s(f.modes_per_level() * levels);
    f.forward(a.data(), s.data());
    f.inverse(s.data(), b.data());
    double err = 0;
    for (std::size_t q = 0; q < a.size(); ++q) err = std::max(err, std::abs(b[q] / (nx * nz) - a[q]));
    EXPECT_LT(err, 1e-14) << nx << "x" << nz;
  }
}
