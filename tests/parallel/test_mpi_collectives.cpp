// The Communicator on two ranks: run by ctest as `mpirun -np 2 test_mpi_collectives`. Every
// rank runs every test; a failure on either makes mpirun exit non-zero.
#include <gtest/gtest.h>

#include <cstring>

#include "pcl_gaml/parallel/communicator.h"
#include "pcl_gaml/parallel/job_progress.h"
#include "pcl_gaml/parallel/partition.h"

using namespace pcl_gaml::parallel;

namespace {
const Communicator& world() { return Communicator::world(); }
}  // namespace

TEST(Mpi, LaunchedAsTwoRanks) {
  EXPECT_TRUE(launchedByMpi());
  EXPECT_EQ(world().size(), 2);
  EXPECT_TRUE(world().distributed());
  EXPECT_EQ(localProcesses(), 2);
}

TEST(Mpi, GatherGivesRankZeroEveryRanksBytesInOrder) {
  // Sizes differ per rank, and one part is empty.
  const std::string mine = world().rank() == 0 ? std::string() : std::string(100000, 'b') + std::string(1, '\0');
  const std::vector<std::string> all = world().gather(mine);
  if (world().root()) {
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0], "");
    EXPECT_EQ(all[1], mine.empty() ? std::string(100000, 'b') + std::string(1, '\0') : mine);
  } else {
    EXPECT_TRUE(all.empty());
  }
}

TEST(Mpi, BroadcastGivesEveryRankRankZerosBytes) {
  const std::string got = world().broadcast(world().root() ? std::string("from zero\0!", 11) : std::string("ignored"));
  EXPECT_EQ(got, std::string("from zero\0!", 11));
}

TEST(Mpi, SumsAreTheSameBitsOnEveryRank) {
  // Values whose float sum depends on the order of additions.
  std::vector<float> v = {world().rank() == 0 ? 1e8f : 1.f, 0.1f * (world().rank() + 1), -3.f};
  std::vector<double> d = {1.0 / 3 + world().rank()};
  world().sum(v);
  world().sum(d);
  EXPECT_FLOAT_EQ(v[1], 0.1f + 0.2f);
  EXPECT_FLOAT_EQ(v[2], -6.f);
  EXPECT_DOUBLE_EQ(d[0], 2.0 / 3 + 1);
  // Rank 0's bits, broadcast, compared on every rank.
  std::string bits(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
  EXPECT_EQ(world().broadcast(bits), bits);
}

TEST(Mpi, JobProgressShowsTheWholeJobOnRankZero) {
  std::vector<int> shown;
  const int per_rank = world().rank() == 0 ? 2 : 5;  // rank 1 has more work
  JobProgress p(world(), 7, [&](int done, int total) {
    EXPECT_EQ(total, 7);
    shown.push_back(done);
  });
  for (int i = 0; i < per_rank; ++i) p.add();
  p.finish();
  if (world().root()) {
    ASSERT_FALSE(shown.empty());
    EXPECT_EQ(shown.back(), 7);  // every unit of both ranks
    EXPECT_TRUE(std::is_sorted(shown.begin(), shown.end()));
  } else {
    EXPECT_TRUE(shown.empty());  // only rank 0 shows
  }
  world().barrier();
}

TEST(Mpi, EveryRankComputesTheSameSplit) {
  const std::vector<int> owner = partitionByCost({3, 1, 4, 1, 5, 9, 2, 6}, world().size());
  std::string bytes(reinterpret_cast<const char*>(owner.data()), owner.size() * sizeof(int));
  EXPECT_EQ(world().broadcast(bytes), bytes);
}

int main(int argc, char** argv) {
  Session session(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int failed = RUN_ALL_TESTS();
  // Both ranks' verdicts: a failure on rank 1 fails the run on rank 0 too.
  std::vector<double> f = {static_cast<double>(failed != 0)};
  Communicator::world().sum(f);
  if (Communicator::world().root() && f[0] > 0) std::fprintf(stderr, "a test failed on %g rank(s)\n", f[0]);
  return f[0] > 0 ? 1 : 0;
}
