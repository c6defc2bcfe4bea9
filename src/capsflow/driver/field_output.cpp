#include "capsflow/driver/field_output.hpp"

namespace capsflow::driver {

FieldOutput::FieldOutput(const std::filesystem::path& run_dir, const fluid::Grid& grid, const fluid::BaseFlow& base,
                         FieldRegion region, long keep_up_to_step)
    : run_dir_(run_dir), series_(run_dir, keep_up_to_step), sampler_(grid, base, region) {}

io::FieldSnapshot FieldOutput::sample(const fluid::FlowField& flow, const fluid::RealArray& mu) { return sampler_.sample(flow, mu); }

void FieldOutput::write(long step, double t, const fluid::FlowField& flow, const fluid::RealArray& mu) {
  series_.write(step, t, sample(flow, mu));
}

void FieldOutput::write(const sim::Simulation& s) {
  if (!s.slab()) return write(s.steps(), s.time(), s.flow(), s.viscosity().centre);
  series_.record(s.steps(), s.time(), s.write_field_snapshot(run_dir_));
}

}  // namespace capsflow::driver
