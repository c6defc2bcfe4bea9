#include "capsflow/config/schema.hpp"

#include <fmt/format.h>

#include <cmath>

#include "capsflow/core/text.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/membrane/law_table.hpp"

namespace capsflow::config {

bool Range::contains(double x) const {
  if (min && (min_open ? !(x > *min) : !(x >= *min))) return false;
  if (max && (max_open ? !(x < *max) : !(x <= *max))) return false;
  return std::isfinite(x);  // NaN and infinities are never physical inputs
}

std::string Range::describe() const {
  // Plain shortest form for messages: "> 0", "8 <= x <= 4096".
  if (min && max)
    return fmt::format("{} {} x {} {}", *min, min_open ? "<" : "<=", max_open ? "<" : "<=", *max);
  if (min) return fmt::format("{} {}", min_open ? ">" : ">=", *min);
  if (max) return fmt::format("{} {}", max_open ? "<" : "<=", *max);
  return "finite";
}

const KeySpec* SectionSpec::find(std::string_view key) const {
  for (const auto& k : keys)
    if (k.name == key) return &k;
  return nullptr;
}

std::vector<std::string> SectionSpec::key_names() const {
  std::vector<std::string> out;
  for (const auto& k : keys) out.push_back(k.name);
  return out;
}

namespace {

Range positive() { return Range{0.0, std::nullopt, true, false}; }
Range non_negative() { return Range{0.0, std::nullopt, false, false}; }
Range closed(double lo, double hi) { return Range{lo, hi, false, false}; }

std::vector<SectionSpec> make_schema() {
  std::vector<SectionSpec> s;

  s.push_back({"domain", false,
               "The fluid box, periodic in x and z, bounded by walls at y = -Ly/2 and y = +Ly/2 (sliding at -+Ly/2 "
               "along x in the default shear flow; [flow] base).",
               {{"size", Kind::real3, "a", "Box lengths Lx, Ly, Lz.", Value{Real3{10.0, 10.0, 10.0}},
                 closed(0.01, 1e4), {}, std::nullopt, false, "",
                 "The box is centred on the origin: x in [-Lx/2, Lx/2), y in [-Ly/2, Ly/2], z in [-Lz/2, Lz/2). "
                 "Bounded so that the solver's numbers stay far from underflow and overflow (lengths are in "
                 "capsule radii: 1e-300 or 1e300 is a typing error, not a case)."}}});

  s.push_back({"grid", false, "The staggered (MAC) fluid grid.",
               {{"cells", Kind::integer3, "", "Cells Nx, Ny, Nz along x, y, z (any size, not only powers of two).",
                 Value{Int3{64, 64, 64}}, closed(8, 4096), {}, std::nullopt, false, "",
                 "The grid spacing is L/N in each direction; the paper uses equal spacings."}}});

  s.push_back({"flow", false, "The suspending fluid.",
               {{"Re", Kind::real, "1", "Reynolds number rho * shear rate * a^2 / mu; 0 solves Stokes flow.",
                 Value{0.0}, non_negative(), {}, std::nullopt, false, "", ""},
                {"base", Kind::choice, "",
                 "The flow between the walls: shear (walls at -+Ly/2, u = y), poiseuille (walls at rest, pressure gradient "
                 "2/Ly: wall shear rate 1, centre-line speed Ly/4) or couette_poiseuille (wall speeds and pressure gradient given).",
                 Value{std::string("shear")}, {}, {"shear", "poiseuille", "couette_poiseuille"}, std::nullopt, false, "",
                 "The unit of rate is the shear rate at the walls, so Ca = mu gamma_wall a / G_s and G = Ca/3 keep their "
                 "meaning (docs/fluid.md, Base flows)."},
                {"wall_speed_bottom", Kind::real, "shear rate a", "x-velocity of the wall y = -Ly/2.", std::nullopt, {}, {},
                 Condition{"base", "couette_poiseuille"}, true, "", ""},
                {"wall_speed_top", Kind::real, "shear rate a", "x-velocity of the wall y = +Ly/2.", std::nullopt, {}, {},
                 Condition{"base", "couette_poiseuille"}, true, "", ""},
                {"pressure_gradient", Kind::real, "mu shear rate / a",
                 "Driving pressure gradient -dp/dx (positive pushes the fluid towards +x).", std::nullopt, {}, {},
                 Condition{"base", "couette_poiseuille"}, true, "", ""},
                {"drive", Kind::choice, "",
                 "What is held fixed in a channel: the pressure gradient of the base flow, or its laminar flow rate (the "
                 "pressure gradient then adjusts at every step; fluid.csv reports it).",
                 Value{std::string("pressure_gradient")}, {}, {"pressure_gradient", "flow_rate"}, std::nullopt, false, "",
                 "flow_rate needs flow.base = \"poiseuille\" or \"couette_poiseuille\" and viscosity_ratio = 1 in every "
                 "capsule (docs/channel.md)."},
                {"initial", Kind::choice, "",
                 "Initial flow: the base flow's steady laminar profile, or rest with the walls and the pressure gradient "
                 "started impulsively (shear: the old name of laminar, with flow.base = \"shear\" only).",
                 Value{std::string("laminar")}, {}, {"laminar", "rest", "shear"}, std::nullopt, false, "", ""},
                {"body_force", Kind::real3, "mu shear rate / a", "Uniform body force per volume on the fluid, on top of the base flow's drive.",
                 Value{Real3{0.0, 0.0, 0.0}}, {}, {}, std::nullopt, false, "",
                 "Runs without capsules only: with capsules a nonzero value is refused (it would not act on them); a "
                 "pressure-driven channel with capsules is flow.base = \"poiseuille\"."}}});

  s.push_back({"solver", false, "Numerical options of the fluid solver.",
               {{"fft_planning", Kind::choice, "", "FFTW planning: estimate (reproducible across processes) or measure (faster transforms, slower start).",
                 Value{std::string("estimate")}, {}, {"estimate", "measure"}, std::nullopt, false, "",
                 "measure plans can differ between processes, so a resumed run is bitwise identical only with estimate."},
                {"viscous_scheme", Kind::choice, "",
                 "Time discretisation of the viscous terms of Navier-Stokes (Re > 0): Crank-Nicolson (second order), "
                 "backward Euler (first order, L-stable), or auto: Crank-Nicolson while dt <= Re h^2, backward Euler beyond.",
                 Value{std::string("auto")}, {}, {"auto", "crank_nicolson", "backward_euler"}, std::nullopt, false, "",
                 "h is the smallest grid spacing. Beyond dt = Re h^2 Crank-Nicolson lets grid-scale modes ring, and with "
                 "the explicit immersed-boundary forces they grow: capsules at Re = 0.01 and 0.001 blew up at dt / (Re h^2) "
                 "= 48 and 200 (docs/coupling.md). Unused at Re = 0."},
                {"krylov_tolerance", Kind::real, "1",
                 "GMRES tolerance of the variable-viscosity solve (capsules with viscosity_ratio != 1), relative preconditioned residual.",
                 Value{1e-8}, positive(), {}, std::nullopt, false, "",
                 "Unused when every capsule has viscosity_ratio = 1. A step whose solve does not reach it stops the run (exit code of a numerical error)."},
                {"krylov_max_iterations", Kind::integer, "", "Most GMRES iterations (each one constant-viscosity solve) per variable-viscosity solve.",
                 Value{std::int64_t{200}}, Range{1.0, std::nullopt, false, false}, {}, std::nullopt, false, "", ""},
                {"krylov_restart", Kind::integer, "", "GMRES restart length: Krylov vectors kept (memory: restart + 4 velocity fields).",
                 Value{std::int64_t{20}}, Range{1.0, std::nullopt, false, false}, {}, std::nullopt, false, "", ""},
                {"krylov_guess", Kind::choice, "",
                 "First GMRES iterate of each variable-viscosity solve: previous (the last step's solution, fewer "
                 "iterations) or zero.",
                 Value{std::string("previous")}, {}, {"previous", "zero"}, std::nullopt, false, "",
                 "Both reach the same tolerance relative to the same norm; their results differ within it. zero gives "
                 "the bits of runs made before 2026-12-25. Unused when every capsule has viscosity_ratio = 1."}}});

  std::vector<std::string> kernels;
  for (const auto& k : ib::kernel_table) kernels.emplace_back(k.name);
  s.push_back({"ib", false, "The immersed-boundary coupling between the membranes and the fluid grid.",
               {{"kernel", Kind::choice, "",
                 "Discrete delta function of the velocity interpolation and the force spreading: peskin4 (Peskin's "
                 "4-point function, support 4 h, the paper's) or peskin3 (Roma, Peskin & Berger's 3-point, support 3 h).",
                 Value{std::string(ib::kernel_table[0].name)}, {}, kernels, std::nullopt, false, "",
                 "Its half-width (2 h or 1.5 h) is the layer next to each wall that no marker may enter, which the "
                 "repulsion, the separation and the packing keep the membranes out of (docs/coupling.md)."},
                {"velocity_correction", Kind::choice, "",
                 "Correction of the interpolated membrane velocity for the kernel's width: none (the paper's plain "
                 "interpolation), smoothing (undo the kernel's O(h^2) smoothing of the velocity), or full (also the O(h) "
                 "kink of the velocity across the membrane). Plain, capsules deform too much: D +8 % at h = a/6.4, G = 0.025.",
                 Value{std::string("none")}, {}, {"none", "smoothing", "full"}, std::nullopt, false, "",
                 "smoothing: U = J(u - beta sum_k delta_k^2 u); full adds gamma h_n^2 / mu_bar P_t J S (P_t F), the markers' "
                 "tangential forces spread, interpolated back and projected on the tangent plane (beta, gamma from the "
                 "kernel: 0.524, 0.557 for peskin4; h_n the spacing along the normal; mu_bar = (1 + viscosity_ratio) / 2). "
                 "Steady D at 64^3, G = 0.0125-0.1: within 1.8 % (smoothing) and 0.5 % (full) of its h -> 0 value, against "
                 "up to 8.8 % with none (docs/validation.md 1a). full makes stiff membranes stiffer in time: a Skalak cell with "
                 "area_dilation = 10 at h = a/3 needed a quarter of the usual time step (the sub-step retries find it). "
                 "ib/velocity_correction.hpp, docs/coupling.md."}}});

  s.push_back({"time", false, "Time stepping. Time is measured in units of 1/shear rate.",
               {{"t_end", Kind::real, "1/shear rate", "Simulated time at which the run stops.", Value{10.0},
                 positive(), {}, std::nullopt, false, "", ""},
                {"dt", Kind::real_or_auto, "1/shear rate",
                 "Time step, or \"auto\" for the stable-step estimate from membrane stiffness and grid spacing.",
                 Value{std::string("auto")}, positive(), {}, std::nullopt, false, "", ""},
                {"max_volume_change", Kind::real, "1",
                 "Largest relative change of a capsule's volume from its initial volume before the run is stopped as unstable; 0: no check.",
                 Value{0.05}, closed(0, 1), {}, std::nullopt, false, "",
                 "Checked every step on the limit surface the membrane forces are computed on (no extra surface evaluation)."},
                {"on_instability", Kind::choice, "",
                 "What a step that goes unstable (a marker moving more than half a grid cell, a non-finite force, the volume guard) does: stop the run, or go back to the state after the last output and take it again in twice as many sub-steps.",
                 Value{std::string("substep")}, {}, {"stop", "substep"}, std::nullopt, false, "",
                 "Each retry is logged. After time.substep_window without trouble the sub-steps halve again, back to one; a retry beyond time.max_substeps stops the run on the error (docs/suspension.md, \"Instabilities\")."},
                {"max_substeps", Kind::integer, "", "Most sub-steps per step after retries (a power of two); 1: never retry.",
                 Value{std::int64_t{32}}, closed(1, 1024), {}, std::nullopt, false, "",
                 "The 74-cell example needed up to 8 in its first 130 shear-rate times (docs/suspension.md); a window at 32 costs 32 steps' work per step, which is still cheaper than a run that stops."},
                {"substep_window", Kind::real, "1/shear rate",
                 "Time run at the finer step after a retry before the sub-steps are halved again.",
                 Value{1.0}, positive(), {}, std::nullopt, false, "", ""}}});

  s.push_back({"output", false, "Time-series output; per-output sections (fields, membranes) add to it.",
               {{"every", Kind::integer, "steps", "Steps between two rows of the time series.",
                 Value{std::int64_t{100}}, closed(1, 1e12), {}, std::nullopt, false, "", ""},
                {"membranes_every", Kind::integer, "steps",
                 "Steps between two membrane snapshots (HDF5 + capsules.xdmf for ParaView); 0: none.",
                 Value{std::int64_t{1000}}, closed(0, 1e12), {}, std::nullopt, false, "",
                 "The first and the last step are written too."},
                {"membranes_refine", Kind::integer, "",
                 "Also write each capsule's limit surface sampled on its control mesh refined this many times (0, 1 or 2), with its curvature, for smooth pictures.",
                 Value{std::int64_t{0}}, closed(0, 2), {}, std::nullopt, false, "",
                 "Group capsule_<i>_refined in the membrane snapshots; each refinement multiplies the triangles by 4. Not for scheme = \"paper\"."},
                {"fields_every", Kind::integer, "steps",
                 "Steps between two fluid snapshots (RUN/fields/*.h5 + fields.xdmf for ParaView); 0: none.",
                 Value{std::int64_t{0}}, closed(0, 1e12), {}, std::nullopt, false, "",
                 "The first and the last step are written too. A volume snapshot of a 64^3 grid is about 20 MB."},
                {"fields", Kind::choice, "", "Where the fluid snapshots sample: the whole box, or the shear plane z = 0 through the box centre.",
                 Value{std::string("shear_plane")}, {}, {"shear_plane", "volume"}, std::nullopt, false, "",
                 "shear_plane is the plane z = Lz/2 of the paper (our coordinates are centred), as in its Figs. 13 and 16."}}});

  s.push_back({"checkpoint", false,
               "Checkpoints in RUN/checkpoint/ (the newest two are kept), from which `capsflow resume` continues bit for bit.",
               {{"every", Kind::integer, "steps", "Steps between two checkpoints; 0: only by the clock and at the end.",
                 Value{std::int64_t{0}}, closed(0, 1e12), {}, std::nullopt, false, "", ""},
                {"minutes", Kind::real, "min", "Wall-clock minutes between two checkpoints; 0: only by steps and at the end.",
                 Value{30.0}, non_negative(), {}, std::nullopt, false, "", ""}}});

  s.push_back({"contact", false,
               "Near-contact and overlap checks between capsules (only with two or more capsules; docs/pairs.md).",
               {{"every", Kind::integer, "steps", "Steps between two overlap checks (output steps are always checked).",
                 Value{std::int64_t{10}}, closed(1, 1e12), {}, std::nullopt, false, "",
                 "A marker moves at most half a grid cell per step, so an overlap found by a check is at most "
                 "every * h / 2 deep."},
                {"range", Kind::real, "a", "Pairs whose membranes come closer than this are measured and written to contacts.csv.",
                 Value{1.0}, positive(), {}, std::nullopt, false, "", ""},
                {"on_overlap", Kind::choice, "", "What a membrane overlap (a point of one capsule inside another) does: stop the run (a numerical error) or log a warning.",
                 Value{std::string("stop")}, {}, {"stop", "warn"}, std::nullopt, false, "", ""},
                {"min_gap_warning", Kind::real_or_auto, "a",
                 "Log a warning when a pair's gap falls below this; \"auto\": the smallest grid spacing; 0: never.",
                 Value{std::string("auto")}, non_negative(), {}, std::nullopt, false, "",
                 "Below about one grid spacing the flow between the membranes is not resolved (docs/pairs.md)."}}});
  s.push_back({"repulsion", false,
               "Short-range repulsion that keeps membranes apart and away from the walls (docs/suspension.md, "
               "\"Contact forces\"): a control point closer than `range` to another capsule's limit surface, or closer "
               "than `wall_range` to the edge of the layer the immersed-boundary kernel cannot enter (its half-width from a wall: 2 h_y for peskin4), "
               "is pushed away with the traction strength (1 - d/range)^2 times its area.",
               {{"strength", Kind::real, "mu shear rate a",
                 "Traction at zero gap (the push per unit membrane area); 0 turns the repulsion off.",
                 Value{30.0}, non_negative(), {}, std::nullopt, false, "",
                 "Its stiffness 2 strength / range limits the time step to 2 range / strength (time.dt = \"auto\" "
                 "respects it). Far apart (gap > range) it adds nothing, so runs without close approaches are unchanged bit for bit."},
                {"range", Kind::real_or_auto, "a",
                 "Gap below which two membranes repel; \"auto\": twice the smallest grid spacing h.",
                 Value{std::string("auto")}, positive(), {}, std::nullopt, false, "",
                 "Two membranes closer than about h move with the same interpolated velocity: the flow cannot slide them "
                 "past each other, and equal and opposite pushes cancel on the grid. The force must act where the gap is "
                 "still resolved (about 2 h) to keep them apart; it stands in for the lubrication film the grid cannot represent."},
                {"wall_range", Kind::real_or_auto, "a",
                 "Distance from the kernel's excluded wall layer (its half-width, 2 h_y for peskin4) below which a membrane is pushed from the wall; \"auto\": range.",
                 Value{std::string("auto")}, positive(), {}, std::nullopt, false, "",
                 "A control point that still reaches the excluded layer stops the run (ib/transfer.cpp)."}}});
  s.push_back({"correction", false,
               "Kinematic corrections after each step's marker advance (docs/suspension.md, \"Corrections\"): each capsule's "
               "volume is restored to its initial value, and membranes are kept at least `min_gap` apart (limit surface to "
               "limit surface) and off the walls' kernel layer, by the smallest control-point displacements that do it.",
               {{"volume", Kind::boolean, "",
                 "Restore each capsule's limit-surface volume to its initial value every step (the immersed boundary leaks "
                 "volume slowly: 1-5 % per 20 shear times at h = a/4).",
                 Value{true}, {}, {}, std::nullopt, false, "",
                 "The displacement is along the gradient of the volume with respect to the control points (the smallest "
                 "that restores it to first order), lagged by one step: the volume stays within one step's drift of the "
                 "initial one. capsules.csv's volume_shift sums its size."},
                {"min_gap", Kind::real_or_auto, "a",
                 "Smallest gap between the limit surfaces of two capsules; closer points are moved apart along the other "
                 "surface's normal; \"auto\": half the smallest grid spacing; 0: off.",
                 Value{std::string("auto")}, non_negative(), {}, std::nullopt, false, "",
                 "A kinematic non-overlap constraint, not a force: it adds no stiffness, so it does not shorten the time "
                 "step, and it changes nothing where capsules are farther apart than min_gap. capsules.csv's contact_shift "
                 "is the centroid displacement it imposed."},
                {"wall_gap", Kind::real_or_auto, "a",
                 "Smallest distance of a control point from the layer at each wall (the kernel half-width, 2 h_y for peskin4) that the immersed-boundary kernel "
                 "may not enter; \"auto\": min_gap; 0: off.",
                 Value{std::string("auto")}, non_negative(), {}, std::nullopt, false, "", ""},
                {"sweeps", Kind::integer, "", "Separation sweeps per step (each re-measures the gaps it corrected).",
                 Value{std::int64_t{4}}, closed(1, 100), {}, std::nullopt, false, "", ""}}});
  s.push_back({"quality", false,
               "Warnings in log.txt when a membrane mesh degrades (the columns min_angle and max_area_ratio of capsules.csv), "
               "checked at every output row; each capsule is reported once each time it crosses a threshold.",
               {{"min_angle_warning", Kind::real, "deg",
                 "Warn when a capsule's smallest control-triangle angle falls below this; 0: never.",
                 Value{10.0}, closed(0, 60), {}, std::nullopt, false, "",
                 "The icosahedral red-cell mesh starts at 31.9 deg; in the 74-cell suspension cells dipped below 10 deg from "
                 "shear-rate time 12 on, and the worst reached 2 deg before the run stopped at 29.5 (docs/suspension.md)."},
                {"max_area_ratio_warning", Kind::real, "1",
                 "Warn when a capsule's largest local area dilation J / J_ref exceeds this; 0: never.",
                 Value{1.5}, non_negative(), {}, std::nullopt, false, "", ""}}});
  s.push_back(
      {"suspension", false,
       "A random suspension: count (or volume_fraction) capsules like the single [[capsule]] table (the template), at "
       "random non-overlapping positions and orientations (docs/suspension.md). Generated when the configuration is "
       "built: `capsflow config show` and the run's config.toml list every capsule with its center and orientation, "
       "and count is written as 0 there so that a resumed run does not pack again.",
       {{"count", Kind::integer, "", "Capsules to generate; 0: none (the [[capsule]] tables are used as given).",
         Value{std::int64_t{0}}, closed(0, 100000), {}, std::nullopt, false, "volume_fraction", ""},
        {"volume_fraction", Kind::real, "1",
         "Target volume fraction N V_capsule / (Lx Ly Lz) instead of count (N is rounded to the nearest integer).",
         std::nullopt, Range{0.0, 0.74, true, false}, {}, std::nullopt, false, "count",
         "The paper's 74 cells in 16 x 4 x 16 are 30.3 %."},
        {"seed", Kind::integer, "", "Seed of the random packing (the same seed gives the same packing).",
         Value{std::int64_t{1}}, closed(0, 9.0e15), {}, std::nullopt, false, "", ""},
        {"min_gap", Kind::real, "a", "Least distance between two capsules (between their bounding bodies).",
         Value{0.1}, non_negative(), {}, std::nullopt, false, "", ""},
        {"wall_gap", Kind::real, "a", "Least distance from a membrane to a wall.", Value{0.3}, positive(), {},
         std::nullopt, false, "",
         "Must exceed the immersed-boundary kernel half-width in y (2 grid spacings domain.size[1] / grid.cells[1] for peskin4, 1.5 for peskin3)."},
        {"max_sweeps", Kind::integer, "", "Most Monte Carlo sweeps of the packing before it gives up.",
         Value{std::int64_t{20000}}, closed(1, 1e9), {}, std::nullopt, false, "", ""}}});

  std::vector<std::string> laws;  // capsule.law: the membrane layer's list (membrane/law_table.hpp)
  for (const auto& l : membrane::law_table) laws.emplace_back(l.name);
  const Condition is_ellipsoid{"shape", "ellipsoid"};
  const Condition is_skalak{"law", "skalak"};
  const Condition is_shell{"law", "shell"};
  const Condition is_biconcave{"shape", "biconcave"};
  const Condition is_oblate_reference{"reference_shape", "oblate"};
  const Condition is_uniform_bending{"bending_reference", "uniform"};
  s.push_back(
      {"capsule", true,
       "One capsule per [[capsule]] table; zero or more. Lengths in units of the capsule radius a.",
       {{"shape", Kind::choice, "", "Initial (and reference) shape.", Value{std::string("sphere")}, {},
         {"sphere", "ellipsoid", "biconcave"}, std::nullopt, false, "",
         "biconcave is the Evans-Fung red blood cell shape."},
        {"axes", Kind::real3, "a", "Semi-axes of the ellipsoid along x, y, z.", std::nullopt, positive(), {},
         is_ellipsoid, true, "", ""},
        {"base", Kind::choice, "", "Base polyhedron of the geodesic control mesh.",
         Value{std::string("icosahedron")}, {}, {"icosahedron", "octahedron"}, std::nullopt, false, "",
         "Elements: 20*4^level (icosahedron: 1280, 5120, 20480) or 8*4^level (octahedron: 2048, 8192, 32768)."},
        {"level", Kind::integer, "", "Number of uniform refinements of the base polyhedron.",
         Value{std::int64_t{4}}, closed(0, 7), {}, std::nullopt, false, "", ""},
        {"scheme", Kind::choice, "", "Subdivision surface evaluated for geometry and forces.",
         Value{std::string("modified_loop")}, {}, {"modified_loop", "loop", "paper"}, std::nullopt, false, "",
         "loop: original Loop (1987); modified_loop: Loop's bounded-curvature scheme (MSR-TR-2001-24); "
         "paper: the hybrid evaluation the paper describes (docs/method.md §5.4)."},
        {"quadrature", Kind::choice, "",
         "Quadrature rule per element for the membrane energy, forces and the limit-surface samples: the paper's "
         "one point (barycentre), or 3 or 6 points.",
         Value{std::string("barycentre")}, {}, {"barycentre", "three_point", "six_point"}, std::nullopt, false, "",
         "One point per element gives the strain 3 conditions per element for the 12 control points its patch "
         "depends on; modes of the control mesh that leave the strain at the barycentres nearly unchanged cost "
         "nearly no energy. Three points did not keep the red-cell meshes healthier (docs/suspension.md, \"Runs of the 74-cell case\"); more points cost proportionally more."},
        {"law", Kind::choice, "", "In-plane constitutive law.", Value{std::string(membrane::law_table[0].name)}, {},
         laws, std::nullopt, false, "",
         "shell: the paper's 3-D neo-Hookean thin shell integrated through the thickness (its mid-surface part is "
         "neo_hookean; the rest adds bending of order E h^3)."},
        {"thickness", Kind::real, "a", "Shell thickness h.", std::nullopt, positive(), {}, is_shell, true, "",
         "The paper does not give h; h / a = 0.03 adds a bending modulus below 1e-4 in units of E h a^2."},
        {"area_dilation", Kind::real, "1", "Skalak area-dilation parameter C.", Value{1.0}, positive(), {},
         is_skalak, false, "", ""},
        {"G", Kind::real, "1",
         "The paper's dimensionless shear rate mu * shear rate * a / (E h); default 0.1 if Ca is not given.",
         Value{0.1}, positive(), {}, std::nullopt, false, "Ca", "G = Ca / 3, since E h = 3 G_s."},
        {"Ca", Kind::real, "1", "Capillary number mu * shear rate * a / G_s (G_s: 2-D shear modulus); Ca = 3 G.",
         std::nullopt, positive(), {}, std::nullopt, false, "G", "Give G or Ca, not both."},
        {"bending", Kind::real, "1", "The paper's bending modulus kappa_B / (a^2 E h) (= kappa_B / (3 a^2 G_s)).",
         Value{0.01}, non_negative(), {}, std::nullopt, false, "", ""},
        {"bending_force", Kind::choice, "", "Discrete bending force.", Value{std::string("exact")}, {},
         {"exact", "paper"}, std::nullopt, false, "",
         "exact: the gradient of the discrete energy; paper: the paper's eqs. 2.16-2.19, which drop the area and "
         "metric variations (about 30 % off the gradient; for comparison only)."},
        {"viscosity_ratio", Kind::real, "1", "Inner over outer viscosity, lambda.", Value{1.0}, positive(), {},
         std::nullopt, false, "", ""},
        {"center", Kind::real3, "a", "Initial centroid.", Value{Real3{0.0, 0.0, 0.0}}, {}, {}, std::nullopt,
         false, "", "x and z are periodic; y must keep the capsule inside the walls."},
        {"inclination", Kind::real, "rad",
         "Initial rotation of the capsule (shape and stress-free reference) about the z axis through its centroid.",
         Value{0.0}, {}, {}, std::nullopt, false, "",
         "Counter-clockwise in the shear plane. The biconcave cell's symmetry axis starts along y, so its disc "
         "lies in the x-z plane and its inclination theta starts at this angle (docs/rbc.md)."},
        {"orientation", Kind::real4, "rad",
         "Initial orientation [axis_x, axis_y, axis_z, angle]: rotation by angle (rad, counter-clockwise looking down "
         "the axis) about the axis through the capsule's centre, applied before the inclination.",
         Value{Real4{0.0, 0.0, 1.0, 0.0}}, {}, {}, std::nullopt, false, "",
         "The axis need not be of unit length but must not be zero. The biconcave cell's symmetry axis is y before "
         "the rotation (its disc in the x-z plane); [1, 0, 0, 1.5707963267948966] turns it to z (the disc in the "
         "shear plane); [0, 0, 1, t] is the same as inclination = t. [suspension] writes one per generated capsule."},
        {"length_scale", Kind::choice, "", "What the length unit a is for the biconcave cell.",
         Value{std::string("volume")}, {}, {"volume", "area", "rim"}, is_biconcave, false, "",
         "volume: a is the radius of the sphere of equal volume (rim radius R0 = 1.38577 a); area: of equal area "
         "(R0 = 1.19697 a); rim: a = R0. Only volume makes the paper's 74 cells fill 30 % of 16a x 16a x 4a."},
        {"reference_shape", Kind::choice, "", "Stress-free state of the in-plane law.",
         Value{std::string("initial")}, {}, {"initial", "sphere", "oblate"}, std::nullopt, false, "",
         "initial: the initial shape itself (force-free at start); sphere / oblate: a sphere or oblate spheroid of "
         "the same area and mesh connectivity (a pre-stressed initial shape; docs/rbc.md)."},
        {"reference_aspect", Kind::real, "1", "Short over long semi-axis of the oblate stress-free spheroid.",
         Value{0.7}, Range{0.0, 1.0, true, false}, {}, is_oblate_reference, false, "",
         "The short axis is the biconcave cell's symmetry axis (y before the inclination). 0.7 gives a reduced "
         "volume of 0.965, a nearly spherical spheroid as in the RBC stress-free-state studies (docs/rbc.md)."},
        {"bending_reference", Kind::choice, "", "Where the reference mean curvature kappa_m^R of the Helfrich energy comes from.",
         Value{std::string("initial")}, {}, {"initial", "stress_free", "uniform"}, std::nullopt, false, "",
         "initial: the initial shape at each quadrature point (no bending moment at start); stress_free: the "
         "reference_shape; uniform: reference_mean_curvature everywhere."},
        {"reference_mean_curvature", Kind::real, "1/a", "Uniform reference mean curvature kappa_m^R.",
         std::nullopt, {}, {}, is_uniform_bending, true, "",
         "Sign as in the code: kappa_m = -1/R on a sphere of radius R (outward normal). Helfrich's spontaneous "
         "curvature in (kappa_B/2)(2H - c0)^2 with H = +1/R on a sphere is c0 = -2 kappa_m^R; 0 is a flat reference."}}});
  return s;
}

}  // namespace

const std::vector<SectionSpec>& schema() {
  static const std::vector<SectionSpec> s = make_schema();
  return s;
}

const SectionSpec* find_section(std::string_view name) {
  for (const auto& sec : schema())
    if (sec.name == name) return &sec;
  return nullptr;
}

std::vector<std::string> section_names() {
  std::vector<std::string> out;
  for (const auto& sec : schema()) out.push_back(sec.name);
  return out;
}

std::string check_allowed(const KeySpec& key, const Value& value) {
  auto range_msg = [&] { return fmt::format("must be {}", key.range.describe()); };
  switch (key.kind) {
    case Kind::choice: {
      const auto& s = std::get<std::string>(value);
      for (const auto& c : key.choices)
        if (c == s) return "";
      std::vector<std::string> quoted;
      for (const auto& c : key.choices) quoted.push_back("\"" + c + "\"");
      return "must be one of " + join_alternatives(quoted);
    }
    case Kind::real:
      return key.range.contains(std::get<double>(value)) ? "" : range_msg();
    case Kind::integer:
      return key.range.contains(static_cast<double>(std::get<std::int64_t>(value))) ? "" : range_msg();
    case Kind::real_or_auto:
      if (std::holds_alternative<std::string>(value)) return "";
      return key.range.contains(std::get<double>(value)) ? "" : range_msg() + " or \"auto\"";
    case Kind::real3:
      for (double x : std::get<Real3>(value))
        if (!key.range.contains(x)) return "every component " + range_msg();
      return "";
    case Kind::real4:
      for (double x : std::get<Real4>(value))
        if (!key.range.contains(x)) return "every component " + range_msg();
      return "";
    case Kind::integer3:
      for (auto x : std::get<Int3>(value))
        if (!key.range.contains(static_cast<double>(x))) return "every component " + range_msg();
      return "";
    case Kind::boolean:
      return "";
  }
  return "";
}

}  // namespace capsflow::config
