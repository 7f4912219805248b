#pragma once
/// \file partition.h
/// Splitting a job's items over its processes by their cost.
#include <vector>

namespace pcl_gaml::parallel {

/// The owner (0 .. parts-1) of each item: the costliest item first, each to the part with the
/// least cost so far (ties: the lowest part; equal costs: the lower item index first). A
/// function of the costs alone, so every rank computes the same split.
///
///   std::vector<int> owner = partitionByCost({5, 1, 1, 3}, 2);  // {0, 1, 1, 1}
std::vector<int> partitionByCost(const std::vector<double>& costs, int parts);

/// The indices of the items `part` owns, ascending.
std::vector<int> itemsOf(const std::vector<int>& owners, int part);

}  // namespace pcl_gaml::parallel
