#pragma once
// A Linear layer (and the ReLU after it) as one oneDNN inner product on LibTorch's own
// row-major memory (onednn_linear.cpp).
#include <torch/types.h>

namespace pcl_gaml::learn::detail {

/// x (M x K, float32, contiguous) times weight^T (weight: N x K, LibTorch's layout) plus
/// bias (N, or undefined), then max(., 0) when `relu`: M x N, float32. The same primitive
/// and kernel as torch::mkldnn_linear (ideep's inner product, forward_training), with the
/// ReLU as its post-op, so the values are torch::relu(torch::mkldnn_linear(...))'s bit for
/// bit (tests/learn: OneDnnLinear.IsLibTorchsMkldnnLinearBitForBit); without the
/// copies into and out of oneDNN's tensors and the ReLU's own pass over memory.
torch::Tensor oneDnnLinear(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias, bool relu);

}  // namespace pcl_gaml::learn::detail
