// The variable-viscosity GMRES and the Neumann Poisson solve on 1-4 MPI ranks against the whole
// grid's (viscosity.hpp, poisson.hpp; each checked against exact solutions in viscosity_test.cpp and
// the indicator tests). Catches: a dot product of one rank's levels (other iterations, other
// bits), a halo level of the velocity or of mu missing from the stress divergence at a slab
// boundary, an edge of mu averaged without the level below or above, the walls' flow U added at
// the wrong heights, a Poisson mode solved with another rank's systems, the mean mode integrated
// on a rank that does not hold it, and a rank without levels that hangs or writes. Run by ctest as
// `mpirun -np P` for P = 1..4.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/poisson.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_halo.hpp"
#include "capsflow/fluid/slab_poisson.hpp"
#include "capsflow/fluid/viscosity.hpp"
#include "pseudo_random.hpp"

using namespace capsflow;
using namespace capsflow::fluid;

namespace {

using test_fields::value_at;

RealArray random_field(std::size_t n, std::uint64_t salt) {
  RealArray a(n);
  for (std::size_t i = 0; i < n; ++i) a[i] = value_at(i, salt);
  return a;
}

// A smooth blob of "inside" (I from 0 to 1) at the cell centres, off-centre so that it spans
// several slabs unevenly.
RealArray blob(const Grid& g) {
  RealArray I(g.size(Location::centre));
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const double x = g.x(Location::centre, i), y = g.y(Location::centre, j) - 0.15 * g.ly, z = g.z(Location::centre, k);
        const double r2 = (x * x + y * y + z * z) / (0.09 * g.ly * g.ly);
        I[g.index(j, i, k)] = 1.0 / (1.0 + r2 * r2);
      }
  return I;
}

// Rows [first, first + count) of a whole field.
RealArray rows(const Grid& g, const RealArray& whole, int first, int count) {
  const auto begin = whole.begin() + static_cast<std::ptrdiff_t>(g.plane() * first);
  return RealArray(begin, begin + static_cast<std::ptrdiff_t>(g.plane() * count));
}

// Largest |part - whole's levels| relative to the whole field's largest value.
double difference(const Grid& g, const RealArray& part, const RealArray& whole, int first) {
  double scale = 0, d = 0;
  for (double v : whole) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < part.size(); ++i) d = std::max(d, std::abs(part[i] - whole[g.plane() * first + i]));
  return scale > 0 ? d / scale : d;
}

double allowed(const Grid& g) {  // as slab_stokes_test.cpp: bitwise for aligned levels
  const std::size_t modes = static_cast<std::size_t>(g.nx) * (g.nz / 2 + 1);
  return g.plane() % 8 == 0 && modes % 4 == 0 ? 0.0 : 1e-13;
}

std::string name(int nx, int ny, int nz) {
  return std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz) + ", " +
         std::to_string(mpi_size(MPI_COMM_WORLD)) + " rank(s)";
}

void expect_poisson_as_whole(int nx, int ny, int nz, int threads) {
  SCOPED_TRACE(name(nx, ny, nz));
  const Grid g(nx, ny, nz, 4.0, 3.0, 2.0);
  const RealArray r = random_field(g.size(Location::centre), 7);
  NeumannPoisson whole(g, 1, Planning::estimate);
  RealArray phi(r.size());
  whole.solve(r, phi);
  SlabNeumannPoisson slabs(g, MPI_COMM_WORLD, threads, Planning::estimate);
  const Slab& s = slabs.slab();
  RealArray part(s.size(g, Location::centre), -1.0);
  slabs.solve(rows(g, r, s.j0, s.nj), part);
  EXPECT_LE(difference(g, part, phi, s.j0), allowed(g));
}

void expect_gmres_as_whole(int nx, int ny, int nz, double lambda, int threads, double alpha = 0.0, double beta = 1.0,
                           bool guess = false) {
  SCOPED_TRACE(name(nx, ny, nz) + ", lambda " + std::to_string(lambda) + ", alpha " + std::to_string(alpha) +
               (guess ? ", from the last solution" : ""));
  const Grid g(nx, ny, nz, 4.0, 3.0, 2.0);
  const RealArray I = blob(g);
  const ViscosityField mu = ViscosityField::from_indicator(g, I, lambda);
  StaggeredVector f(g);
  f.x = random_field(f.x.size(), 1);
  f.y = random_field(f.y.size(), 2);
  f.z = random_field(f.z.size(), 3);
  const KrylovOptions cold{1e-11, 200, 8};  // restarts every 8 iterations
  const KrylovOptions opt{1e-11, 200, 8, guess};
  const BaseFlow base = BaseFlow::shear();
  const double mu0 = preconditioner_viscosity(std::min(1.0, lambda), std::max(1.0, lambda));
  VariableViscositySolver whole(g, alpha, beta, mu0, opt, 1, Planning::estimate, base);
  FlowField w(g);
  StaggeredVector f_before = f;  // a guess: the solution for a force 2 % larger
  for (auto* a : {&f_before.x, &f_before.y, &f_before.z})
    for (double& v : *a) v *= 1.02;
  if (guess) VariableViscositySolver(g, alpha, beta, mu0, cold, 1, Planning::estimate, base).solve(mu, f_before, w);
  const KrylovReport rw = whole.solve(mu, f, w);

  VariableViscositySolver slabs(g, alpha, beta, mu0, opt, MPI_COMM_WORLD, threads, Planning::estimate, base);
  const Slab& s = slabs.slab();
  // mu on this rank's levels and a halo level each side, from the indicator's rows there.
  const SlabHalo halo(g, s, MPI_COMM_WORLD, Location::centre, 1, 1);
  ViscosityField part_mu(g, slabs.centre_levels());
  if (s.nj > 0) {
    EXPECT_EQ(halo.first(), slabs.span().first);
    part_mu.assign_indicator(g, rows(g, I, halo.first(), halo.levels()), lambda, LevelSpan::slab_viscosity(s, halo.first()));
    // Every value it set is the whole grid's.
    EXPECT_EQ(difference(g, part_mu.centre, mu.centre, halo.first()), 0.0);
    for (const auto* a : {&part_mu.xy, &part_mu.yz}) {
      const RealArray& whole_edges = a == &part_mu.xy ? mu.xy : mu.yz;
      EXPECT_EQ(difference(g, rows(g, *a, s.j0 - halo.first(), s.nj + 1), whole_edges, s.j0), 0.0);
    }
    EXPECT_EQ(difference(g, rows(g, part_mu.xz, s.j0 - halo.first(), s.nj), mu.xz, s.j0), 0.0);
  }
  StaggeredVector part_f = slab_vector(g, s);
  copy_slab_from_whole(g, s, Location::x_face, f.x, part_f.x);
  copy_slab_from_whole(g, s, Location::y_face, f.y, part_f.y);
  copy_slab_from_whole(g, s, Location::z_face, f.z, part_f.z);
  FlowField part = slab_flow(g, s);
  if (guess) {
    StaggeredVector part_before = slab_vector(g, s);
    copy_slab_from_whole(g, s, Location::x_face, f_before.x, part_before.x);
    copy_slab_from_whole(g, s, Location::y_face, f_before.y, part_before.y);
    copy_slab_from_whole(g, s, Location::z_face, f_before.z, part_before.z);
    VariableViscositySolver(g, alpha, beta, mu0, cold, MPI_COMM_WORLD, threads, Planning::estimate, base)
        .solve(part_mu, part_before, part);
  }
  const KrylovReport rs = slabs.solve(part_mu, part_f, part);
  EXPECT_EQ(rs.iterations, rw.iterations);
  if (!guess) {
    EXPECT_GT(rw.iterations, opt.restart);  // the restarts were exercised
  }
  if (allowed(g) == 0.0) {
    EXPECT_EQ(rs.residual, rw.residual);
  }
  EXPECT_LE(difference(g, part.u.x, w.u.x, s.j0), allowed(g));
  EXPECT_LE(difference(g, part.u.y, w.u.y, s.j0), allowed(g));  // the face above the slab included
  EXPECT_LE(difference(g, part.u.z, w.u.z, s.j0), allowed(g));
  EXPECT_LE(difference(g, part.p, w.p, s.j0), allowed(g));
}

}  // namespace

TEST(SlabNeumannPoisson, MatchesTheWholeGridSolve) {
  expect_poisson_as_whole(16, 12, 8, 1);
  expect_poisson_as_whole(12, 18, 10, 2);  // 18 levels: the last rank holds fewer
  expect_poisson_as_whole(8, 6, 8, 1);     // 6 levels on 4 ranks: rank 3 holds none
  expect_poisson_as_whole(10, 7, 9, 1);    // odd planes: round-off
}

TEST(SlabVariableViscosity, GmresMatchesTheWholeGridsIterationsAndSolution) {
  expect_gmres_as_whole(16, 12, 8, 5.0, 1);
  expect_gmres_as_whole(16, 18, 8, 0.2, 2);
  expect_gmres_as_whole(8, 6, 8, 3.0, 1);   // a rank without levels
  expect_gmres_as_whole(10, 7, 9, 2.0, 1);  // odd planes: round-off
  expect_gmres_as_whole(16, 12, 8, 4.0, 1, 30.0, 0.5);  // a Navier-Stokes step's coefficients
  expect_gmres_as_whole(16, 12, 8, 5.0, 2, 0.0, 1.0, true);  // from the last solution (solver.krylov_guess)
  expect_gmres_as_whole(8, 6, 8, 3.0, 1, 30.0, 0.5, true);
}
