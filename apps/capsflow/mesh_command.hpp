#pragma once
// `capsflow mesh RUN_DIR|CHECKPOINT`: the health of every capsule's mesh in a
// checkpoint. For each capsule, the smallest corner angle of its control-mesh
// triangles and of the same triangles drawn through the vertices' limit points
// (the surface the membrane law sees), now and at the start of the run.
//
// Why both: the control points of a cell are its limit points filtered by the
// inverse of the limit stencil, which amplifies the short wavelengths of a
// distortion (up to 4 times for the regular Loop mask, whose eigenvalues lie in
// [1/4, 1]). The quality watch and capsules.csv report the control mesh; this
// tells how much of its degradation the limit surface shares (docs/suspension.md,
// "Where the long run stopped").
#include <filesystem>
#include <string>

namespace capsflow::app {

// The report `capsflow mesh` prints; reads RUN/config.toml and the newest intact checkpoint of
// RUN (or the given checkpoint file of RUN/checkpoint/). Writes nothing.
std::string mesh_health_report(const std::filesystem::path& run_or_checkpoint);

}  // namespace capsflow::app
