#pragma once
/// \file model_colours.h
/// The object's appearance as the context views saw it: a chromaticity per model point, for
/// the dense search's colour check (registration::DensePoseSearch::setColours); and the
/// segmentation a pose implies.
#include <algorithm>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "pcl_gaml/annotated_view.h"

namespace pcl_gaml {

/// Each view's visible object pixels (every `pixel_stride`-th row and column, with depth) are
/// moved into object coordinates by the view's pose and given to the nearest model point
/// when it lies within `max_distance` metres; a point's chromaticity is the mean of what it
/// got, NaN when it got nothing (never seen). Throws InvalidInput when `model_points` is empty.
///
///   auto chroma = modelChromaticity(sampleSurface(object.mesh, 2000, 0), views, 0.02 * object.diameter);
std::vector<Eigen::Vector3f> modelChromaticity(const std::vector<Eigen::Vector3f>& model_points,
                                               const std::vector<AnnotatedView>& views, double max_distance,
                                               int pixel_stride = 2);

/// The chromaticity of each of `to_points`: that of the nearest of `from_points` within
/// `max_distance`, else NaN. How an embedding file's appearance reaches a model sampled anew.
/// Throws InvalidInput when `from_points` and `from_chroma` differ in size.
std::vector<Eigen::Vector3f> transferChromaticity(const std::vector<Eigen::Vector3f>& from_points,
                                                  const std::vector<Eigen::Vector3f>& from_chroma,
                                                  const std::vector<Eigen::Vector3f>& to_points, double max_distance);

/// For each of `colours` (chromaticities): is there one of `palette` (the object's seen
/// colours; NaN entries ignored) within `tolerance` (Euclidean)? NaN colours (too dark to
/// tell) match. An empty or all-NaN palette matches everything.
std::vector<bool> matchesPalette(const std::vector<Eigen::Vector3f>& palette, const std::vector<Eigen::Vector3f>& colours,
                                 double tolerance);

/// matchesPalette() with the palette's index built once, for a caller that asks every frame
/// (PoseTracker); the colours of one call are searched in one batch.
///
///   const ColourPalette palette(model_chroma);
///   std::vector<bool> keep = palette.matches(scene_chroma, 0.05);
class ColourPalette {
 public:
  explicit ColourPalette(const std::vector<Eigen::Vector3f>& palette);
  ~ColourPalette();
  ColourPalette(const ColourPalette&) = delete;
  ColourPalette& operator=(const ColourPalette&) = delete;
  std::vector<bool> matches(const std::vector<Eigen::Vector3f>& colours, double tolerance) const;

 private:
  struct Index;
  std::unique_ptr<Index> index_;  ///< null: no seen colour, everything matches
};

/// ColourPalette::matches() for every colour at once, as a table over chromaticity (r, g)
/// (b = 1 - r - g) in cells of side 1 / `bins`: for a whole frame's pixels (the coarse pass's
/// colour-restricted seeds), where a kd-tree query per pixel would cost more than the pass. A
/// cell matches when its centre lies within `tolerance` plus half the cell's diagonal of a
/// palette colour, so every colour matches() accepts is accepted here too (a few beside them
/// as well). Too dark to tell (r + g + b < 0.1) matches, as in matches().
///
///   const PaletteTable table(ColourPalette(model_chroma), 0.05);
///   if (table.matches(p.r, p.g, p.b)) ...  // 0..255 values
class PaletteTable {
 public:
  PaletteTable(const ColourPalette& palette, double tolerance, int bins = 128);
  bool matches(float r, float g, float b) const {
    const float sum = r + g + b;
    if (all_ || !(sum >= 0.1f * 255.f)) return true;
    const int i = std::min(bins_ - 1, static_cast<int>(r / sum * bins_));
    const int j = std::min(bins_ - 1, static_cast<int>(g / sum * bins_));
    return cells_[static_cast<size_t>(i) * bins_ + j] != 0;
  }
  /// Matching cells over cells with r + g <= 1: how selective the palette is.
  double fraction() const;

 private:
  int bins_;
  bool all_ = false;  ///< an empty palette: everything matches
  std::vector<unsigned char> cells_;
};

/// The colour gate: the entries of `indices` whose colour (`colours`, one per entry) `palette`
/// matches within `tolerance`. `indices` stays as it is when fewer than `min_kept`, or than
/// `min_fraction` of them, would be left (a palette the frame's lighting does not reach).
/// Returns the share of the entries that matched (0 when there are none).
double keepPaletteColours(const ColourPalette& palette, const std::vector<Eigen::Vector3f>& colours, double tolerance,
                          int min_kept, double min_fraction, std::vector<int>& indices);

/// Indices of `points` (camera frame) within `max_distance` of `model_points` posed by
/// `object_to_camera`: the segmentation a pose implies (the pipeline's second pass).
std::vector<int> pointsNearPosedModel(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& model_points, const Pose& object_to_camera,
                                      double max_distance);

}  // namespace pcl_gaml
