#pragma once
// Pictures of the fluid: per output step, the velocity and vorticity at the
// cell centres, the pressure and the viscosity mu, in the whole box or on the
// shear plane (sim/field_sampling.hpp), written as an HDF5 + XDMF series that
// ParaView opens (io::FieldSeries). On MPI slabs the ranks write each step's
// file together, each its own levels (Simulation::write_field_snapshot), and
// this rank (0) adds the step to the XDMF series.
#include <filesystem>

#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/io/field_series.hpp"
#include "capsflow/sim/field_sampling.hpp"
#include "capsflow/sim/simulation.hpp"

namespace capsflow::driver {

using config::FieldRegion;  // volume or shear_plane ([output] fields)

class FieldOutput {
 public:
  // keep_up_to_step >= 0: a resumed run, which keeps the earlier steps of fields.xdmf.
  FieldOutput(const std::filesystem::path& run_dir, const fluid::Grid& grid, const fluid::BaseFlow& base, FieldRegion region,
              long keep_up_to_step = -1);
  // The snapshot of a simulation's flow at its step (collective on MPI slabs).
  void write(const sim::Simulation& s);
  // `viscosity_centres`: mu at the cell centres (grid order).
  void write(long step, double t, const fluid::FlowField& flow, const fluid::RealArray& viscosity_centres);
  // The snapshot write() would write (for tests).
  io::FieldSnapshot sample(const fluid::FlowField& flow, const fluid::RealArray& viscosity_centres);
  const std::filesystem::path& xdmf() const { return series_.xdmf_path(); }

 private:
  std::filesystem::path run_dir_;
  io::FieldSeries series_;
  sim::FieldSampler sampler_;
};

}  // namespace capsflow::driver
