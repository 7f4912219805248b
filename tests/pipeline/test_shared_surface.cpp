// Answers of several objects that claim the same pixels (shared_surface.h): the share of one
// surface on another, counted in the other's cells, and who keeps a surface.
#include <gtest/gtest.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/pipeline/shared_surface.h"

using namespace pcl_gaml;

namespace {
constexpr int kWidth = 320;
// The pixels of a w x h box at (u0, v0), every `step`-th pixel in each direction.
ClaimedSurface box(int u0, int v0, int w, int h, double cell, int step = 1) {
  ClaimedSurface s;
  s.width = kWidth;
  s.cell = cell;
  for (int v = v0; v < v0 + h; v += step)
    for (int u = u0; u < u0 + w; u += step) s.pixels.push_back(v * kWidth + u);
  return s;
}
}  // namespace

TEST(SharedSurface, TheShareIsThePartOfOneSurfaceInTheOthersCells) {
  const ClaimedSurface a = box(40, 40, 40, 40, 4.0);
  EXPECT_DOUBLE_EQ(shareOn(a, a), 1.0);
  EXPECT_DOUBLE_EQ(shareOn(box(200, 40, 40, 40, 4.0), a), 0.0);  // elsewhere
  // Half of b over a (a's cells are 4 px, both aligned on them): half of b's pixels.
  EXPECT_DOUBLE_EQ(shareOn(box(60, 40, 40, 40, 4.0), a), 0.5);
  // Sparser pixels of a still claim their cells: b's pixels between them count as on a.
  EXPECT_DOUBLE_EQ(shareOn(box(40, 40, 40, 40, 1.0), box(40, 40, 40, 40, 4.0, 4)), 1.0);
  // ... but not at 1 px cells.
  EXPECT_NEAR(shareOn(box(40, 40, 40, 40, 1.0), box(40, 40, 40, 40, 1.0, 4)), 1.0 / 16.0, 1e-12);
  // Not symmetric: a small surface inside a large one lies all on it, not the other way.
  const ClaimedSurface small = box(50, 50, 8, 8, 4.0);
  EXPECT_DOUBLE_EQ(shareOn(small, a), 1.0);
  EXPECT_NEAR(shareOn(a, small), 144.0 / 1600.0, 1e-12);  // its 3 x 3 cells of 4 px
  EXPECT_EQ(shareOn(ClaimedSurface{kWidth, 4.0, {}}, a), 0.0);
  ClaimedSurface other_frame = a;
  other_frame.width = 640;
  EXPECT_THROW(shareOn(other_frame, a), InvalidInput);
}

TEST(SharedSurface, TheMoreConfidentAnswerKeepsTheSurfaceAndTheOtherObjectsOnItAreTaken) {
  const std::vector<ClaimedSurface> s = {
      box(60, 40, 40, 40, 4.0),   // 0: object 1, on the mug's surface by half
      box(40, 40, 40, 40, 4.0),   // 1: object 0, the mug
      box(200, 40, 40, 40, 4.0),  // 2: object 2, elsewhere
      box(44, 40, 40, 40, 4.0),   // 3: object 0 again (a copy): never against its own
      box(40, 44, 40, 40, 4.0),   // 4: object 3, on the mug
  };
  const std::vector<int> owner = {1, 0, 2, 0, 3};
  const std::vector<double> confidence = {0.2, 0.9, 0.1, 0.5, 0.95};
  // 4 is the most confident: it keeps its surface, and the mug (mostly on it) is taken, then
  // so is the copy; 0 lies half on 4 and is taken at 0.4, kept at 0.6; 2 is elsewhere.
  EXPECT_EQ(claimSurfaces(s, confidence, owner, 0.4), (std::vector<int>{4, 4, -1, 4, -1}));
  EXPECT_EQ(claimSurfaces(s, confidence, owner, 0.95), (std::vector<int>{-1, -1, -1, -1, -1}));
  // Without 4, the mug keeps its surface, its copy stays, and 0 is taken by it at 0.5.
  const std::vector<ClaimedSurface> s4(s.begin(), s.begin() + 4);
  const std::vector<double> c4(confidence.begin(), confidence.begin() + 4);
  const std::vector<int> o4(owner.begin(), owner.begin() + 4);
  EXPECT_EQ(claimSurfaces(s4, c4, o4, 0.5), (std::vector<int>{1, -1, -1, -1}));
  EXPECT_EQ(claimSurfaces(s4, c4, o4, 0.0), (std::vector<int>{-1, -1, -1, -1}));  // off
  EXPECT_THROW(claimSurfaces(s4, c4, owner, 0.5), InvalidInput);
}
