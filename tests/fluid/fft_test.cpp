// Catches: a wrong spectral layout (mode = ix*(Nz/2+1) + kz per y-level), a wrong sign convention
// (the solvers' symbols assume FFTW's e^{-i k x}), a wrong batch stride between y-levels, and
// forward/inverse not being inverse up to the factor Nx*Nz, for odd and even sizes and 2 threads.
#include "capsflow/fluid/fft.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// The level-by-level transforms (fft.hpp): the levels a solver transforms itself inside its own
// region are those of the whole-field call, and no thread count changes a bit. Odd Nx Nz puts the
// levels' byte offsets in several alignment classes (a plan each). Catches: a level executed with
// the plan of another alignment class, a wrong level offset, a thread split that drops or repeats
// a level.
TEST(PlaneFft, LevelsAreTheSameBitsForAnyThreadCountAndAnySplit) {
  for (auto [nx, nz] : {std::pair{8, 8}, {9, 7}, {6, 5}}) {
    const int levels = 11;
    RealArray a(static_cast<std::size_t>(nx) * nz * levels);
    for (std::size_t q = 0; q < a.size(); ++q) a[q] = std::cos(0.91 * q) + 0.01 * static_cast<double>(q % 5);
    PlaneFft one(nx, nz, levels, 1, Planning::estimate);
    const std::size_t n = one.modes_per_level() * levels;
    SpectralArray ref(n);
    one.forward(a.data(), ref.data());
    for (int threads : {2, 3}) {
      PlaneFft f(nx, nz, levels, threads, Planning::estimate);
      SpectralArray s(n), parts(n);
      f.forward(a.data(), s.data());
      f.forward_levels(a.data(), parts.data(), 0, 4);  // a split of our own: 4 + 7 levels
      f.forward_levels(a.data(), parts.data(), 4, levels);
      for (std::size_t q = 0; q < n; ++q) {
        ASSERT_EQ(s[q], ref[q]) << nx << "x" << nz << ", " << threads << " threads, entry " << q;
        ASSERT_EQ(parts[q], ref[q]) << nx << "x" << nz << ", levels in two parts, entry " << q;
      }
      RealArray back(a.size()), back_parts(a.size());
      SpectralArray s2(n);
      std::copy(ref.data(), ref.data() + n, s2.data());
      f.inverse(s.data(), back.data());
      f.inverse_levels(s2.data(), back_parts.data(), 0, 5);
      f.inverse_levels(s2.data(), back_parts.data(), 5, levels);
      for (std::size_t q = 0; q < a.size(); ++q) ASSERT_EQ(back[q], back_parts[q]) << nx << "x" << nz << ", point " << q;
    }
  }
}
