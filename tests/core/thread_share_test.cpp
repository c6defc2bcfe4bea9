// Catches: a split that drops or repeats an item, leaves a thread idle while another has two more,
// or hands out the items out of thread order (the callers rely on contiguous, ordered blocks).
#include "capsflow/core/thread_share.hpp"

#include <gtest/gtest.h>

using namespace capsflow;

TEST(ThreadShare, CoversTheItemsOnceInThreadOrder) {
  for (int n : {0, 1, 7, 64, 65})
    for (int T : {1, 2, 3, 8}) {
      int next = 0;
      for (int t = 0; t < T; ++t) {
        const ItemRange r = thread_share(n, t, T);
        EXPECT_EQ(r.begin, next) << n << " items, " << T << " threads";
        EXPECT_LE(r.end - r.begin, n / T + 1);
        EXPECT_GE(r.end - r.begin, n / T);
        next = r.end;
      }
      EXPECT_EQ(next, n);
    }
}
