#include "pcl_gaml/parallel/partition.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace pcl_gaml::parallel {

std::vector<int> partitionByCost(const std::vector<double>& costs, int parts) {
  if (parts < 1) throw std::invalid_argument("partitionByCost: need at least one part");
  std::vector<int> order(costs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return costs[a] > costs[b]; });
  std::vector<double> load(static_cast<size_t>(parts), 0.0);
  std::vector<int> owner(costs.size(), 0);
  for (int i : order) {
    const int p = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    owner[i] = p;
    load[p] += costs[i];
  }
  return owner;
}

std::vector<int> itemsOf(const std::vector<int>& owners, int part) {
  std::vector<int> out;
  for (size_t i = 0; i < owners.size(); ++i)
    if (owners[i] == part) out.push_back(static_cast<int>(i));
  return out;
}

}  // namespace pcl_gaml::parallel
