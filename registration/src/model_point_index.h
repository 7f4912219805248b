#pragma once
// Nearest model point queries for the dense pose search (private to registration/).
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include <flann/flann.hpp>

namespace pcl_gaml {
namespace registration {

/// The model points (object coordinates) with two ways to find the nearest one:
///  - nearest(): a FLANN kd-tree, exact or (eps > 0) approximate, searched in batches (one
///    query at a time through pcl::KdTreeFLANN enters an OpenMP region per point, which
///    cost 3 us a query here);
///  - nearestFast(): a voxel grid around the model whose cells hold the few model points
///    nearest their centre, laid out on first use and each cell filled when a query first
///    lands in it (most of the 55 000 cells of a round object are never asked: filling them
///    all took about 60 ms per object). ICP asks it for each correspondence (tens of
///    thousands of queries per frame); a query outside the grid falls back to the tree.
class ModelPointIndex {
 public:
  /// `xyz`: n x 3, row-major.
  explicit ModelPointIndex(std::vector<float> xyz);
  size_t size() const { return data_.size() / 3; }
  /// Model point `i` (x, y, z): the copy the queries just read, likelier in the cache than
  /// the caller's own.
  const float* point(int i) const { return &data_[3 * static_cast<size_t>(i)]; }

  /// Nearest model point of each query (n x 3, row-major): indices and squared distances.
  /// `eps` > 0: approximate, the returned point may be up to (1 + eps) x farther than the nearest.
  void nearest(const std::vector<float>& queries, std::vector<int>& index, std::vector<float>& d2,
               float eps = 0.f) const;

  /// The nearest of the candidates of each query's grid cell. The answer can be farther
  /// than the true nearest point by at most the cell's diagonal (1/32 of the model's box
  /// diagonal), and is exact when the true one is among the cell's candidates, as it
  /// almost always is near the surface.
  ///
  /// `beyond` (optional): the caller only needs answers within this distance. A query
  /// outside the grid is then answered index -1, d2 = +infinity without the tree, which is
  /// exact in what matters: the grid reaches gridMargin() beyond the model's box, so such
  /// a query is farther than that from every model point. When beyond > 0.99 gridMargin(),
  /// only the queries outside the grid that lie farther than `beyond` from the model's box
  /// are answered so (their nearest point is farther still); the others get their point.
  /// By default every query gets its point.
  ///
  /// `xyz` (optional): each answer's model point (n x 3, row-major; zeros for index -1),
  /// the copy the query just compared, still in the cache: point(index) without its read.
  void nearestFast(const std::vector<float>& queries, std::vector<int>& index, std::vector<float>& d2,
                   float beyond = std::numeric_limits<float>::infinity(), std::vector<float>* xyz = nullptr) const;
  /// How far beyond the model's box the grid reaches (builds the grid on first use).
  float gridMargin() const;

 private:
  void buildGrid() const;
  /// The candidates of cell `c` (x fastest), once: the first query in it fills them.
  void fillCell(size_t c) const;

  std::vector<float> data_;
  std::unique_ptr<flann::Index<flann::L2_Simple<float>>> tree_;
  // The grid, built once (copies of a search share this object, maybe across threads).
  mutable std::once_flag grid_once_;
  mutable float origin_[3] = {0, 0, 0};
  mutable float cell_ = 1.f, inverse_cell_ = 1.f;
  mutable int dims_[3] = {0, 0, 0};
  mutable float margin_ = 0.f;
  mutable float box_lo_[3] = {0, 0, 0}, box_hi_[3] = {0, 0, 0};  ///< the model points' bounding box
  static constexpr int kCandidates = 8;
  /// A cell's candidates: their coordinates side by side (x, y, z, four at a time in SSE2,
  /// each the model point's own float) and their indices. One 128-byte cell per query, two
  /// cache lines fetched ahead, instead of the 16-byte index list and eight scattered model
  /// points it held before session 35, whose gathers were most of a query's instructions.
  struct alignas(64) Cell {
    float x[kCandidates], y[kCandidates], z[kCandidates];
    int32_t index[kCandidates];
  };
  /// x fastest; allocated uninitialised (a cell's pages are first touched when it is filled:
  /// about half the cells of a search's grid ever are).
  mutable std::unique_ptr<Cell[]> cells_;
  /// Per cell: 1 once its candidates are written (release; a reader acquires). Fills are
  /// serialised by one of kFillLocks mutexes (by cell), so copies of a search may query
  /// from several threads.
  mutable std::unique_ptr<std::atomic<uint8_t>[]> filled_;
  static constexpr int kFillLocks = 16;
  mutable std::mutex fill_locks_[kFillLocks];
  /// The slot of the nearest of a cell's candidates to `p` (the first of equals), and its
  /// squared distance.
  [[gnu::always_inline]] static inline int nearestCandidate(const float* p, const Cell& cell, float& best_d2);
  void nearestInGrid(const std::vector<float>& queries, std::vector<int>& index, std::vector<float>& d2,
                     float beyond, std::vector<float>* xyz) const;
};

}  // namespace registration
}  // namespace pcl_gaml
