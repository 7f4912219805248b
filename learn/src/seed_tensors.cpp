#include "networks.h"
#include "pcl_gaml/error.h"

namespace pcl_gaml::learn::detail {

namespace {
torch::Tensor rows(const FeatureMatrix& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), m.cols()}, torch::kFloat32).clone();
}

void check(const SeedInput& f, size_t index, int neighbours, bool need_geometry) {
  const std::string where = "seed frame " + std::to_string(index) + ": ";
  const auto n = f.xyz.rows();
  if (n == 0) throw InvalidInput(where + "no seed points");
  if (!need_geometry) return;
  if (f.xyz.cols() != 3 || f.normals.rows() != n || f.normals.cols() != 3 || f.rgb.rows() != n || f.rgb.cols() != 3)
    throw InvalidInput(where + "xyz, normals and rgb must all be N x 3");
  if (f.pixels.rows() != n || f.pixels.cols() != 2) throw InvalidInput(where + "pixels must be N x 2");
  if (f.neighbours.rows() != n || f.neighbours.cols() < neighbours)
    throw InvalidInput(where + "neighbours must be N x " + std::to_string(neighbours) + " or wider");
  if (f.neighbours.size() > 0 && (f.neighbours.minCoeff() < 0 || f.neighbours.maxCoeff() >= n))
    throw InvalidInput(where + "neighbour index out of range");
  if (f.image.empty() || f.image.type() != CV_8UC3) throw InvalidInput(where + "image must be 8-bit BGR");
  if (!f.xyz.allFinite() || !f.normals.allFinite() || !f.rgb.allFinite())
    throw InvalidInput(where + "xyz, normals or rgb contain NaN");
}
}  // namespace

SeedTensors toTensors(const std::vector<const SeedInput*>& frames, int neighbours, float geometry_scale) {
  SeedTensors s;
  const bool precomputed = !frames.empty() && frames.front()->precomputed.size() > 0;
  std::vector<torch::Tensor> xyz, normals, rgb, nbr, pre;
  int64_t offset = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const SeedInput& f = *frames[i];
    check(f, i, neighbours, !precomputed);
    const int64_t n = f.xyz.rows();
    s.frame_sizes.push_back(n);
    if (precomputed) {
      if (f.precomputed.rows() != n) throw InvalidInput("seed frame " + std::to_string(i) + ": precomputed rows != seeds");
      pre.push_back(rows(f.precomputed));
      offset += n;
      continue;
    }
    xyz.push_back(rows(f.xyz) * geometry_scale);
    normals.push_back(rows(f.normals));
    rgb.push_back(rows(f.rgb) - 0.5f);
    const IndexMatrix cols = f.neighbours.leftCols(neighbours);
    nbr.push_back(torch::from_blob(const_cast<int*>(cols.data()), {n, neighbours}, torch::kInt32).to(torch::kInt64) + offset);
    offset += n;

    cv::Mat image = f.image.isContinuous() ? f.image : f.image.clone();
    const int64_t H = image.rows, W = image.cols;
    torch::Tensor img = torch::from_blob(image.data, {H, W, 3}, torch::kUInt8).to(torch::kFloat32);
    img = img.flip(2).permute({2, 0, 1}).unsqueeze(0) / 255.f - 0.5f;  // BGR -> RGB, centred
    s.images.push_back(img.contiguous());
    torch::Tensor px = torch::from_blob(const_cast<int*>(f.pixels.data()), {n, 2}, torch::kInt32).to(torch::kFloat32);
    const torch::Tensor size = torch::tensor({static_cast<float>(W), static_cast<float>(H)});
    s.grids.push_back(((px + 0.5f) / size * 2.f - 1.f).reshape({1, 1, n, 2}));
  }
  if (precomputed) {
    s.precomputed = torch::cat(pre, 0);
    return s;
  }
  s.xyz = torch::cat(xyz, 0);
  s.normals = torch::cat(normals, 0);
  s.rgb = torch::cat(rgb, 0);
  s.neighbours = torch::cat(nbr, 0);
  return s;
}

}  // namespace pcl_gaml::learn::detail
