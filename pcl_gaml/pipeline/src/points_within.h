#pragma once
// Which queries have a point within a distance (points_within.cpp): the one question the
// pipeline's second pass and its instances ask of a posed model.
#include <vector>

#include <Eigen/Core>

namespace pcl_gaml::detail {

/// For each query, whether some point lies within `max_distance` of it: a squared distance
/// summed as FLANN's L2_Simple sums it ((dx dx + dy dy) + dz dz in float) and compared with
/// max_distance^2 in double, as NearestPoint::within compares its nearest one, so the two
/// agree on every query. The points go in a dense grid of cells at least max_distance wide
/// over their box; a query looks at the 27 cells around its own and stops at the first point
/// near enough. No kd-tree to build per pose (a posed model of 2000 points and 1024 seeds took
/// 0.9 ms through NearestPoint).
std::vector<char> pointsWithin(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& queries,
                               double max_distance);

}  // namespace pcl_gaml::detail
