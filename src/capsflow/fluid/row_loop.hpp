#pragma once
// Internal helper of the stencil kernels: one periodic row in z with the wrap-around points peeled
// off, so the middle loop has plain neighbours k-1, k+1 and vectorises.
namespace capsflow::fluid::detail {

template <class F>
__attribute__((always_inline)) inline void periodic_row(int nz, F&& body) {
  body(0, nz - 1, 1 % nz);
#pragma omp simd
  for (int k = 1; k < nz - 1; ++k) body(k, k - 1, k + 1);
  if (nz > 1) body(nz - 1, nz - 2, 0);
}

}  // namespace capsflow::fluid::detail
