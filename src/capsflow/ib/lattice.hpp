#pragma once
// Where the unknowns of one staggered component sit, as the immersed boundary
// sees them: three axes of equally spaced nodes, periodic or bounded. Field
// storage is flat, index (j * nx + i) * nz + k (y slowest, z fastest), the
// layout of the fluid solver. The immersed boundary knows nothing else of the
// fluid.
namespace capsflow::ib {

struct Axis {
  int n = 0;             // nodes
  double origin = 0;     // position of node 0 [a]
  double h = 1;          // spacing [a]
  bool periodic = false; // period n * h
};

struct Lattice {
  Axis x, y, z;
  long size() const { return static_cast<long>(x.n) * y.n * z.n; }
  long index(int j, int i, int k) const { return (static_cast<long>(j) * x.n + i) * z.n + k; }
  double cell_volume() const { return x.h * y.h * z.h; }
};

}  // namespace capsflow::ib
