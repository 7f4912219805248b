#include "model_point_index.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pcl_gaml {
namespace registration {

namespace {
// Cells per model box diagonal, and the margin around the box (x its diagonal). The ICP's
// correspondence gate starts at 0.3 diameter (at most 0.3 box diagonal), so a query
// outside the grid gets no correspondence in the default configuration; it falls back to
// the tree anyway. Each cell takes one kd-tree query, when first asked (about 55 000 cells
// for a round object).
constexpr float kCellsPerDiagonal = 32.f;
constexpr float kRelativeMargin = 0.3f;
}  // namespace

ModelPointIndex::ModelPointIndex(std::vector<float> xyz) : data_(std::move(xyz)) {
  tree_ = std::make_unique<flann::Index<flann::L2_Simple<float>>>(flann::Matrix<float>(data_.data(), size(), 3),
                                                                  flann::KDTreeSingleIndexParams(15));
  tree_->buildIndex();
}

void ModelPointIndex::nearest(const std::vector<float>& queries, std::vector<int>& index, std::vector<float>& d2,
                              float eps) const {
  const size_t n = queries.size() / 3;
  index.resize(n);
  d2.resize(n);
  if (n == 0) return;
  flann::Matrix<int> i(index.data(), n, 1);
  flann::Matrix<float> d(d2.data(), n, 1);
  flann::SearchParams params(-1, eps, false);
  params.cores = 1;
  // FLANN's interface takes a non-const matrix but only reads the queries.
  tree_->knnSearch(flann::Matrix<float>(const_cast<float*>(queries.data()), n, 3), i, d, 1, params);
}

void ModelPointIndex::buildGrid() const {
  float lo[3], hi[3];
  for (int c = 0; c < 3; ++c) {
    lo[c] = hi[c] = data_[c];
    for (size_t i = 1; i < size(); ++i) {
      lo[c] = std::min(lo[c], data_[3 * i + c]);
      hi[c] = std::max(hi[c], data_[3 * i + c]);
    }
  }
  const float diagonal = std::max(1e-6f, std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                                   (hi[2] - lo[2]) * (hi[2] - lo[2])));
  for (int c = 0; c < 3; ++c) box_lo_[c] = lo[c], box_hi_[c] = hi[c];
  cell_ = diagonal / kCellsPerDiagonal;
  const float margin = kRelativeMargin * diagonal;
  margin_ = margin;
  for (int c = 0; c < 3; ++c) {
    origin_[c] = lo[c] - margin;
    dims_[c] = static_cast<int>(std::ceil((hi[c] - lo[c] + 2 * margin) / cell_));
  }
  const size_t cells = static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2];
  cells_.reset(new Cell[cells]);  // default-initialised: left as the allocator gives it
  filled_.reset(new std::atomic<uint8_t>[cells]);
  for (size_t c = 0; c < cells; ++c) filled_[c].store(0, std::memory_order_relaxed);
  inverse_cell_ = 1.f / cell_;
}

void ModelPointIndex::fillCell(size_t c) const {
  std::lock_guard<std::mutex> lock(fill_locks_[c % kFillLocks]);
  if (filled_[c].load(std::memory_order_acquire) != 0) return;
  const size_t x = c % dims_[0], y = (c / dims_[0]) % dims_[1], z = c / (static_cast<size_t>(dims_[0]) * dims_[1]);
  float centre[3] = {origin_[0] + (static_cast<int>(x) + 0.5f) * cell_, origin_[1] + (static_cast<int>(y) + 0.5f) * cell_,
                     origin_[2] + (static_cast<int>(z) + 0.5f) * cell_};
  const int m = std::min<int>(kCandidates, static_cast<int>(size()));
  int nn[kCandidates];
  float d2[kCandidates];
  flann::Matrix<int> i(nn, 1, m);
  flann::Matrix<float> d(d2, 1, m);
  flann::SearchParams params(-1, 0.f, false);
  params.cores = 1;
  tree_->knnSearch(flann::Matrix<float>(centre, 1, 3), i, d, m, params);
  // Fewer model points than kCandidates: repeat the last, so queries need no bounds check.
  Cell& cell = cells_[c];
  for (int j = 0; j < kCandidates; ++j) {
    const int k = nn[std::min(j, m - 1)];
    cell.index[j] = k;
    cell.x[j] = data_[3 * static_cast<size_t>(k)];
    cell.y[j] = data_[3 * static_cast<size_t>(k) + 1];
    cell.z[j] = data_[3 * static_cast<size_t>(k) + 2];
  }
  filled_[c].store(1, std::memory_order_release);
}

float ModelPointIndex::gridMargin() const {
  std::call_once(grid_once_, [this] { buildGrid(); });
  return margin_;
}

void ModelPointIndex::nearestFast(const std::vector<float>& queries, std::vector<int>& index, std::vector<float>& d2,
                                  float beyond, std::vector<float>* xyz) const {
  std::call_once(grid_once_, [this] { buildGrid(); });
  nearestInGrid(queries, index, d2, beyond, xyz);
}

inline int ModelPointIndex::nearestCandidate(const float* p, const Cell& cell, float& best_d2) {
#if defined(__SSE2__)
  // The eight squared distances four at a time, each (dx dx + dy dy) + dz dz in float as the
  // scan below sums it; the first candidate of the least distance wins, as in the scan.
  static_assert(kCandidates == 8, "two groups of four");
  const __m128 qx = _mm_set1_ps(p[0]), qy = _mm_set1_ps(p[1]), qz = _mm_set1_ps(p[2]);
  auto four = [&](int j) {
    const __m128 dx = _mm_sub_ps(qx, _mm_load_ps(cell.x + j));
    const __m128 dy = _mm_sub_ps(qy, _mm_load_ps(cell.y + j));
    const __m128 dz = _mm_sub_ps(qz, _mm_load_ps(cell.z + j));
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
  };
  const __m128 lo = four(0), hi = four(4);
  __m128 m = _mm_min_ps(lo, hi);
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
  const int mask = _mm_movemask_ps(_mm_cmpeq_ps(lo, m)) | (_mm_movemask_ps(_mm_cmpeq_ps(hi, m)) << 4);
  best_d2 = _mm_cvtss_f32(m);
  return mask == 0 ? 0 : __builtin_ctz(static_cast<unsigned>(mask));
#else
  auto distance = [&](int j) {
    const float dx = p[0] - cell.x[j], dy = p[1] - cell.y[j], dz = p[2] - cell.z[j];
    return dx * dx + dy * dy + dz * dz;
  };
  int best = 0;
  best_d2 = distance(0);
  for (int j = 1; j < kCandidates; ++j) {
    const float dj = distance(j);
    if (dj < best_d2) best_d2 = dj, best = j;
  }
  return best;
#endif
}

void ModelPointIndex::nearestInGrid(const std::vector<float>& queries, std::vector<int>& index, std::vector<float>& d2,
                                    float beyond, std::vector<float>* xyz) const {
  // (0.99: the grid's far edge is computed in float, and may fall a hair short of the margin.)
  const bool skip_outside = beyond <= 0.99f * margin_;
  // Otherwise a query outside the grid is still skipped when the model's box (which holds
  // every model point) is farther than `beyond` from it, with a little room for rounding.
  const double beyond2 = std::isfinite(beyond) ? 1.0001 * static_cast<double>(beyond) * beyond : -1.0;
  auto beyondTheBox = [&](const float* p) {
    if (beyond2 < 0.0) return false;
    double b2 = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double below = static_cast<double>(box_lo_[c]) - p[c], above = static_cast<double>(p[c]) - box_hi_[c];
      const double out = std::max({below, above, 0.0});
      b2 += out * out;
    }
    return b2 > beyond2;  // NaN compares false: the tree answers it, as before
  };
  const size_t n = queries.size() / 3;
  index.resize(n);
  d2.resize(n);
  if (xyz) xyz->resize(3 * n);
  std::vector<float> outside;
  std::vector<size_t> outside_at;
  // Two passes: each query's cell first (its candidates fetched ahead; `index` holds the
  // cell, -1 outside the grid), then the nearest of its candidates; the cells' reads were most
  // of a query's time. (A grid has at most about 52^3 cells: an int holds them.)
  std::vector<int>& cell_of = index;
  for (size_t q = 0; q < n; ++q) {
    const float* p = &queries[3 * q];
    int cell[3];
    bool inside = true;
    for (int c = 0; c < 3 && inside; ++c) {
      const float f = (p[c] - origin_[c]) * inverse_cell_;
      inside = f >= 0.f && f < static_cast<float>(dims_[c]);  // also false for NaN
      cell[c] = inside ? static_cast<int>(f) : 0;
    }
    if (!inside) {
      cell_of[q] = -1;
      continue;
    }
    const size_t c = (static_cast<size_t>(cell[2]) * dims_[1] + cell[1]) * dims_[0] + cell[0];
    cell_of[q] = static_cast<int>(c);
    const char* cell_bytes = reinterpret_cast<const char*>(&cells_[c]);
    __builtin_prefetch(cell_bytes);
    __builtin_prefetch(cell_bytes + 64);
    __builtin_prefetch(&filled_[c]);
  }
  for (size_t q = 0; q < n; ++q) {
    const float* p = &queries[3 * q];
    if (cell_of[q] < 0) {
      if (skip_outside || beyondTheBox(p)) {
        index[q] = -1;
        d2[q] = std::numeric_limits<float>::infinity();
        if (xyz) std::fill_n(&(*xyz)[3 * q], 3, 0.f);
        continue;
      }
      outside.insert(outside.end(), p, p + 3);
      outside_at.push_back(q);
      continue;
    }
    const size_t c = static_cast<size_t>(cell_of[q]);
    if (filled_[c].load(std::memory_order_acquire) == 0) fillCell(c);
    const Cell& cell = cells_[c];
    const int slot = nearestCandidate(p, cell, d2[q]);
    index[q] = cell.index[slot];
    if (xyz) {
      float* out = &(*xyz)[3 * q];
      out[0] = cell.x[slot], out[1] = cell.y[slot], out[2] = cell.z[slot];
    }
  }
  if (outside_at.empty()) return;
  std::vector<int> far_index;
  std::vector<float> far_d2;
  nearest(outside, far_index, far_d2, 0.5f);
  for (size_t j = 0; j < outside_at.size(); ++j) {
    index[outside_at[j]] = far_index[j];
    d2[outside_at[j]] = far_d2[j];
    if (xyz) std::copy_n(point(far_index[j]), 3, &(*xyz)[3 * outside_at[j]]);
  }
}

}  // namespace registration
}  // namespace pcl_gaml
