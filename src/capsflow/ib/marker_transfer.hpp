#pragma once
// The immersed-boundary transfer of a whole step at once (paper eqs. 2.3, 2.4; docs/coupling.md):
// the markers of every capsule, their kernel weights on the three face lattices of the MAC grid
// computed once (locate), the three force components spread onto the three face grids in one
// parallel region (spread), and the three velocity components interpolated at the same markers in
// another (interpolate). The forces are spread and the velocity interpolated at the same positions
// X^n, so the weights serve both.
//
// Why not ib::spread / ib::interpolate per capsule and component: those open a parallel region
// each (2 x 3 x 74 regions per step in the 74-cell run) and compute the weights six times per
// marker, serially; on two threads the regions' wake-ups and barriers cost more than the work they
// share (issue #17, docs/performance.md).
//
// Results are bitwise those of ib::spread and ib::interpolate called capsule by capsule and
// component by component: the same weights (ib/stencil.hpp), each field's sums in the same
// (capsule, marker) order, each thread owning whole y-levels of each field; so they are also the
// same for any thread count.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/ib/lattice.hpp"
#include "capsflow/ib/stencil.hpp"

namespace capsflow::ib {

// The y-levels of a lattice that a field array holds: its row 0 is lattice level `first` (which may
// lie below the lattice, e.g. -1 for a slab of y-faces that starts at the wall) and it has `count`
// rows. The whole lattice is {0, L.y.n}. On MPI a rank's fields hold its slab's levels
// (fluid/slab.hpp): spreading writes its own rows only, interpolation reads its own and a halo's.
struct LevelWindow {
  int first = 0;
  int count = 0;
};

// What three force fields held after their last locate_and_spread: every level set to one value
// per field, plus the markers' contributions on the rows (level, x) they reached. Kept by the owner
// of the fields, beside them, and given to each locate_and_spread onto them: the next spread then
// sets back only those rows instead of every level of each field (at 64^3 the three whole fields
// are 6 MB of stores per step, 3.6 % of the built-in case's step; docs/performance.md), with the
// same bits. The owner promises that nothing else writes the fields between two spreads; forget()
// after anything that does (the next spread then sets every level again).
class SpreadRecord {
 public:
  void forget() { valid_ = false; }

 private:
  friend class MarkerTransfer;
  bool valid_ = false;
  std::array<std::uint64_t, 3> value_bits_{};          // the values, as bits (+0 and -0 differ)
  std::array<const double*, 3> fields_{};              // the arrays described
  std::array<LevelWindow, 3> window_{};                // the rows they hold
  std::array<std::vector<unsigned char>, 3> touched_;  // per field: rows [level - window.first][x] reached
};

class MarkerTransfer {
 public:
  // `lattices[d]`: the lattice of velocity component d (x-, y-, z-faces).
  MarkerTransfer(const std::array<Lattice, 3>& lattices, Kernel kernel);

  // The markers of this step: one set per capsule, in capsule order (pointers stay valid until
  // the next locate). `names[c]`: "capsule c control point", for the error of a marker whose
  // kernel would reach through a wall (a NumericalError, thrown here and not in the parallel
  // stages; the first such marker in capsule, component, point, axis order, as ib::spread names it).
  void locate(const std::vector<const std::vector<Vec3>*>& sets, const std::vector<std::string>& names);

  // fields[d] += sum_I F_I[d] D_h(x - X_I) on lattice d (F [mu shear rate a^2]; fields: force per volume).
  // With set_to, every level of lattice d is first set to (*set_to)[d] by the thread that owns it
  // (fields[d] = set_to[d] + sum_I ...): no serial pass over the fields before the spread.
  void spread(const std::vector<const std::vector<Vec3>*>& forces, const std::array<double*, 3>& fields,
              const std::array<double, 3>* set_to = nullptr) const;

  // locate(sets, names), then spread(forces, fields, &set_to), in one parallel region instead of
  // two. Levels of a field outside its lattice (the wall levels of the y-faces, when fields[1]
  // starts at the first interior face) are not touched, here or in spread(). The same bits as
  // filling the fields, locate and spread. With `record` (the fields' own, see SpreadRecord), only
  // the rows the last spread reached are set back when the fields, their windows and set_to are
  // those of the record; otherwise every level, as without it.
  void locate_and_spread(const std::vector<const std::vector<Vec3>*>& sets, const std::vector<std::string>& names,
                         const std::vector<const std::vector<Vec3>*>& forces, const std::array<double*, 3>& fields,
                         const std::array<double, 3>& set_to, SpreadRecord* record = nullptr);

  // U_I[d] = sum_grid fields[d] D_h(x - X_I) h^3, written into out[c][i].
  void interpolate(const std::array<const double*, 3>& fields, const std::vector<std::vector<Vec3>*>& out) const;

  // Fields that hold only some levels (MPI slabs). Spreading writes the rows of `windows[d]` that
  // lie in lattice d, in every marker's (capsule, marker) order, so each point gets the sum it gets
  // on the whole lattice, bitwise. Until called again, spread() and locate_and_spread() use them.
  void restrict_spreading_to(const std::array<LevelWindow, 3>& windows) { spread_window_ = windows; }
  // Markers whose y lies outside [y_lo, y_hi) [a] get their y weights only, their x and z supports
  // left empty: on MPI slabs the markers whose kernels cannot reach this rank's levels, which it
  // neither spreads nor interpolates, so their x and z weights would be work for nothing. The
  // wall check (the y support) is still made for every marker. Until called again, locate() and
  // locate_and_spread() use it; by default no marker is left out.
  void restrict_locating_to(double y_lo, double y_hi) {
    locate_lo_ = y_lo;
    locate_hi_ = y_hi;
  }
  // The same for the markers near the y-levels [j0, j0 + nj) of spacing hy whose level 0 starts at
  // y_bottom [a] (an MPI slab's): within the kernel's support half-width plus a cell of them; none
  // when nj = 0 (a rank without levels).
  void restrict_locating_to_levels(double y_bottom, double hy, int j0, int nj) {
    const double reach = (support_half_width(kernel_) + 1.0) * hy, bottom = y_bottom + j0 * hy;
    if (nj > 0) restrict_locating_to(bottom - reach, bottom + nj * hy + reach);
    else restrict_locating_to(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  }
  // interpolate() at the markers m with mine[m] != 0 only (markers numbered over all capsules in
  // order; the others are left as they are), from fields holding the rows of `windows`: the same
  // sums, bitwise, for each marker whose support lies in the windows. Throws NumericalError naming
  // the first marker of `mine` whose support does not.
  void interpolate(const std::array<const double*, 3>& fields, const std::array<LevelWindow, 3>& windows,
                   const std::vector<char>& mine, const std::vector<std::vector<Vec3>*>& out) const;
  // The support of marker m along y on lattice d (after locate): [first, first + count) of its levels.
  LevelWindow y_support(std::size_t m, int lattice) const {
    const Stencil1D& s = weights(m, lattice, 1);
    return {s.count > 0 ? s.node[0] : 0, s.count};
  }
  std::size_t markers() const { return offset_.empty() ? 0 : offset_.back(); }

 private:
  // Per axis, the distinct axes of the three lattices (faces or centres): 1 or 2.
  struct AxisUse {
    std::array<Axis, 3> distinct;
    int count = 0;
    std::array<int, 3> of_lattice{};  // lattice d uses distinct[of_lattice[d]]
  };
  // The pieces of the public calls; the *_share ones run on every thread of a parallel region.
  void size_for(const std::vector<const std::vector<Vec3>*>& sets);
  bool locate_share(const std::vector<const std::vector<Vec3>*>& sets);
  void throw_for_outside(const std::vector<const std::vector<Vec3>*>& sets, const std::vector<std::string>& names) const;
  // With record: rows_only[d] says that field d holds set_to but on the rows the record marks.
  void spread_share(const std::vector<const std::vector<Vec3>*>& forces, const std::array<double*, 3>& fields,
                    const std::array<double, 3>* set_to, SpreadRecord* record = nullptr,
                    const std::array<bool, 3>& rows_only = {}) const;
  std::array<bool, 3> prepare(SpreadRecord& record, const std::array<double*, 3>& fields,
                              const std::array<double, 3>& set_to) const;
  bool interpolate_markers(const std::array<const double*, 3>& fields, const std::array<LevelWindow, 3>& windows,
                           const std::vector<char>* mine, const std::vector<std::vector<Vec3>*>& out) const;
  const Stencil1D& weights(std::size_t marker, int lattice, int axis) const {
    return stencils_[(marker * 3 + axis) * 2 + axes_[axis].of_lattice[lattice]];
  }

  std::array<Lattice, 3> lattices_;
  Kernel kernel_;
  std::array<AxisUse, 3> axes_;
  std::array<LevelWindow, 3> whole_, spread_window_;  // the whole lattices; where spreading writes
  std::vector<std::size_t> offset_;   // capsule c's markers are [offset_[c], offset_[c+1])
  std::vector<Stencil1D> stencils_;   // per marker, axis and distinct axis (2 slots)
  std::vector<char> outside_;         // per marker: some support reaches through a wall
  double locate_lo_ = -std::numeric_limits<double>::infinity();  // markers located in full: y in [lo, hi)
  double locate_hi_ = std::numeric_limits<double>::infinity();
};

}  // namespace capsflow::ib
