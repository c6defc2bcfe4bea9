#pragma once
// The static share of one thread in a loop of n items: contiguous, in thread order, sizes that
// differ by at most one. For code that divides work inside its own parallel region (y-levels of a
// field, Fourier modes, markers) so that each item has one owner and no reduction is needed; the
// owner does not change any result, so the split may change with the thread count.
namespace capsflow {

struct ItemRange {
  int begin, end;
};

inline ItemRange thread_share(int n, int t, int T) {
  const int base = n / T, extra = n % T;
  const int begin = t * base + (t < extra ? t : extra);
  return {begin, begin + base + (t < extra ? 1 : 0)};
}

}  // namespace capsflow
