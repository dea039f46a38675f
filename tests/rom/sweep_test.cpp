// The sweep's Pareto front and failure reasons (src/rom/sweep.h).
#include <gtest/gtest.h>

#include <cmath>

#include "rom/sweep.h"

namespace burrow::rom {
namespace {

TEST(Sweep, ParetoFrontKeepsTheUndominatedPointsSortedByAdvance) {
  //                          0     1     2     3     4     5    6
  std::vector<double> adv = {0.01, 0.02, 0.02, 0.03, 0.015, NAN, 0.04};
  std::vector<double> epm = {100, 150, 120, 300, 200, 1, -1};
  // 4 is beaten by 2; 1 by 2 (same advance, cheaper); 5 and 6 are not valid points
  EXPECT_EQ(ParetoFront(adv, epm), (std::vector<size_t>{0, 2, 3}));
  EXPECT_TRUE(ParetoFront({}, {}).empty());
}

TEST(Sweep, FailureReasonNamesTheStatusOrTheRefusedKey) {
  EXPECT_EQ(SweepFailureReason("anchor_slip", "shaft anchor slipped in SE"), "anchor_slip");
  EXPECT_EQ(SweepFailureReason("invalid_point",
                               "ip.depth = 0.34 m: must be >= the probe's length 0.41 m (shaft + neck + tip + cone)"),
            "invalid_point: ip.depth");
  EXPECT_EQ(SweepFailureReason("invalid_point", "chamber.diameter = 0.7 m: must exceed"),
            "invalid_point: chamber.diameter");
  EXPECT_EQ(SweepFailureReason("invalid_point", "something odd"), "invalid_point");
}

}  // namespace
}  // namespace burrow::rom
