#include "capsflow/sim/field_sampling.hpp"

#include "capsflow/core/agreed_errors.hpp"
#include "capsflow/core/error.hpp"

namespace capsflow::sim {

FieldSampler::FieldSampler(const fluid::Grid& grid, const fluid::BaseFlow& base, FieldRegion region)
    : grid_(grid), base_(base), region_(region) {}

io::FieldSnapshot FieldSampler::frame(std::optional<std::pair<std::size_t, std::size_t>> rows) const {
  const auto& g = grid_;
  io::FieldSnapshot s;
  const auto nx = static_cast<std::size_t>(g.nx), ny = static_cast<std::size_t>(g.ny), nz = static_cast<std::size_t>(g.nz);
  s.shape = region_ == FieldRegion::volume ? std::vector<std::size_t>{nz, ny, nx} : std::vector<std::size_t>{ny, nx};
  const fluid::Location c = fluid::Location::centre;
  s.origin = {g.x(c, 0), g.y(c, 0), region_ == FieldRegion::volume ? g.z(c, 0) : 0.0};
  s.spacing = {g.hx, g.hy, g.hz};
  if (rows) s.part = true, s.y_first = rows->first, s.y_count = rows->second;
  return s;
}

// (Nz, rows, Nx) for the volume, (rows, Nx) on the plane z = 0.
std::vector<double> FieldSampler::layout(const fluid::Grid& g, const fluid::RealArray& f, int from, int count) const {
  const auto rows = static_cast<std::size_t>(count);
  if (region_ == FieldRegion::shear_plane) {
    const fluid::RealArray plane = fluid::plane_z0(g, f);
    const auto first = plane.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(from) * g.nx);
    return std::vector<double>(first, first + static_cast<std::ptrdiff_t>(rows * g.nx));
  }
  std::vector<double> out(static_cast<std::size_t>(g.nz) * rows * g.nx);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < count; ++j)
      for (int i = 0; i < g.nx; ++i) out[(static_cast<std::size_t>(k) * rows + j) * g.nx + i] = f[g.index(from + j, i, k)];
  return out;
}

std::vector<double> FieldSampler::layout(const fluid::Grid& g, const fluid::CentreVector& v, int from, int count) const {
  const std::vector<double> x = layout(g, v.x, from, count), y = layout(g, v.y, from, count), z = layout(g, v.z, from, count);
  std::vector<double> out(3 * x.size());
  for (std::size_t n = 0; n < x.size(); ++n) {
    out[3 * n] = x[n];
    out[3 * n + 1] = y[n];
    out[3 * n + 2] = z[n];
  }
  return out;
}

io::FieldSnapshot FieldSampler::sample(const fluid::FlowField& flow, const fluid::RealArray& mu) {
  const auto& g = grid_;
  fluid::velocity_at_centres(g, flow.u, velocity_);
  fluid::vorticity_at_centres(g, flow.u, base_, vorticity_);
  io::FieldSnapshot s = frame(std::nullopt);
  s.scalars = {{"pressure", layout(g, flow.p, 0, g.ny)}, {"viscosity", layout(g, mu, 0, g.ny)}};
  s.vectors = {{"velocity", layout(g, velocity_, 0, g.ny)}, {"vorticity", layout(g, vorticity_, 0, g.ny)}};
  return s;
}

// The slab's levels with one more on each side (none beyond a wall) form a small whole grid whose
// ends are walls: at a true wall that is the whole grid's own wall treatment, and next to a halo
// level only that level's values are wrong, which are not kept.
io::FieldSnapshot FieldSampler::sample_slab(const fluid::Slab& slab, MPI_Comm comm, const fluid::FlowField& part,
                                            const fluid::RealArray* viscosity_ghosted) {
  using fluid::Location;
  if (!halos_)
    halos_.emplace(Halos{fluid::SlabHalo(grid_, slab, comm, Location::x_face, 1, 1),
                         // y-faces: those of the ghosted cells and the one above the last
                         fluid::SlabHalo(grid_, slab, comm, Location::y_face, 1, 2),
                         fluid::SlabHalo(grid_, slab, comm, Location::z_face, 1, 1),
                         fluid::SlabHalo(grid_, slab, comm, Location::centre, 1, 1)});
  halos_->x.fill(part.u.x, ghosted_.u.x);
  halos_->y.fill(part.u.y, ghosted_.u.y);
  halos_->z.fill(part.u.z, ghosted_.u.z);
  halos_->p.fill(part.p, ghosted_.p);
  fluid::Grid local = grid_;  // hy stays Ly/Ny
  local.ny = halos_->p.levels();
  on_every_rank(comm, [&] {  // (every rank, those without levels too: a collective call)
    if (slab.nj > 0 && (halos_->y.first() != halos_->p.first() || halos_->y.levels() != local.ny + 1))
      throw IoError("field snapshot on slabs: the y-face halo does not match the cells'");
    if (viscosity_ghosted != nullptr && viscosity_ghosted->size() != ghosted_.p.size())
      throw IoError("field snapshot on slabs: the viscosity does not hold the levels of the pressure's halo");
  });
  if (slab.nj == 0) {  // no levels: nothing to sample, but the collective write still to join
    io::FieldSnapshot s = frame(std::pair<std::size_t, std::size_t>(static_cast<std::size_t>(slab.j0), 0));
    s.scalars = {{"pressure", {}}, {"viscosity", {}}};
    s.vectors = {{"velocity", {}}, {"vorticity", {}}};
    return s;
  }
  fluid::velocity_at_centres(local, ghosted_.u, velocity_);
  fluid::vorticity_at_centres(local, ghosted_.u, base_, vorticity_);
  if (viscosity_ghosted == nullptr) unit_viscosity_.assign(local.size(Location::centre), 1.0);
  const fluid::RealArray& mu = viscosity_ghosted != nullptr ? *viscosity_ghosted : unit_viscosity_;
  const int from = slab.j0 - halos_->p.first();
  io::FieldSnapshot s = frame(std::pair<std::size_t, std::size_t>(static_cast<std::size_t>(slab.j0), static_cast<std::size_t>(slab.nj)));
  s.scalars = {{"pressure", layout(local, ghosted_.p, from, slab.nj)}, {"viscosity", layout(local, mu, from, slab.nj)}};
  s.vectors = {{"velocity", layout(local, velocity_, from, slab.nj)}, {"vorticity", layout(local, vorticity_, from, slab.nj)}};
  return s;
}

}  // namespace capsflow::sim
