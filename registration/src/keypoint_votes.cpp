#include "pcl_gaml/registration/keypoint_votes.h"

#include <string>

#include "pcl_gaml/error.h"

namespace pcl_gaml {
namespace registration {

void KeypointVotes::validate() const {
  if (points.rows() == 0)
    throw InvalidInput("KeypointVotes: field 'points': empty, no votes to cluster");
  if (offsets.rows() != points.rows() || offsets.cols() != 3 * kNumKeypoints)
    throw InvalidInput("KeypointVotes: field 'offsets': expected " +
                       std::to_string(points.rows()) + " x " +
                       std::to_string(3 * kNumKeypoints) + ", got " +
                       std::to_string(offsets.rows()) + " x " + std::to_string(offsets.cols()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite())
      throw InvalidInput("KeypointVotes: field 'points': row " + std::to_string(i) +
                         " is NaN or infinite");
    if (!offsets.row(i).allFinite())
      throw InvalidInput("KeypointVotes: field 'offsets': row " + std::to_string(i) +
                         " is NaN or infinite");
  }
}

}  // namespace registration
}  // namespace pcl_gaml
