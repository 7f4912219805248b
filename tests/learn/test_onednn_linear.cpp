// detail::oneDnnLinear against LibTorch's own oneDNN products: torch::mkldnn_linear on
// oneDNN tensors, then torch::relu, as forwardMlp computed every MLP of the networks (the
// onednn math) up to session 33. Equal to the bit, on the networks' shapes and on odd ones.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "onednn_linear.h"
#include "pcl_gaml/error.h"

using pcl_gaml::learn::detail::oneDnnLinear;

namespace {

torch::Tensor libTorchs(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias, bool relu) {
  torch::Tensor y = torch::mkldnn_linear(x.contiguous().to_mkldnn(), weight.to_mkldnn(), bias);
  if (relu) y = torch::relu(y);
  return y.to_dense();
}

struct Shape {
  int64_t rows, in, out;
};

}  // namespace

TEST(OneDnnLinear, IsLibTorchsMkldnnLinearBitForBit) {
  torch::NoGradGuard no_grad;
  torch::manual_seed(7);
  // The keypoint decoder's point x keypoint x edge rows (256 x 9 x 9), a frame's seeds, the
  // segmentation head's two outputs, the decoder's three, a few rows, and widths that are
  // no multiple of a vector.
  const std::vector<Shape> shapes = {{20736, 128, 128}, {1024, 64, 64}, {1024, 128, 2}, {2304, 128, 3},
                                     {5, 6, 64},        {333, 37, 19}};
  for (const int threads : {1, 2}) {
    torch::set_num_threads(threads);
    for (const Shape& s : shapes) {
      for (const bool with_bias : {true, false}) {
        for (const bool relu : {true, false}) {
          const torch::Tensor x = torch::randn({s.rows, s.in});  // negative values too
          const torch::Tensor weight = torch::randn({s.out, s.in}) / std::sqrt(static_cast<double>(s.in));
          const torch::Tensor bias = with_bias ? torch::randn({s.out}) : torch::Tensor();
          const torch::Tensor got = oneDnnLinear(x, weight, bias, relu);
          const torch::Tensor want = libTorchs(x, weight, bias, relu);
          ASSERT_EQ(got.sizes(), want.sizes());
          EXPECT_TRUE(torch::equal(got, want))
              << s.rows << " x " << s.in << " -> " << s.out << (with_bias ? " with" : " without") << " bias, relu "
              << relu << ", " << threads << " threads: largest difference "
              << (got - want).abs().max().item<float>();
          if (relu) {
            EXPECT_GE(got.min().item<float>(), 0.f);
          }
          // Not a copy of something else: the product itself, to float32 rounding.
          torch::Tensor direct = torch::matmul(x, weight.t());
          if (with_bias) direct = direct + bias;
          if (relu) direct = torch::relu(direct);
          EXPECT_TRUE(torch::allclose(got, direct, 1e-4, 1e-4));
        }
      }
    }
  }
  torch::set_num_threads(1);
}

// A layer's weights are converted to oneDNN's layout once and kept: a weight changed in place
// (as an optimiser step or a model load does) must give the new product at the next call, a
// fresh weight tensor that reuses a freed one's memory must not get its conversion, and a weight
// used at other row counts (which may want another layout) gives the right product at each.
TEST(OneDnnLinear, KeptWeightsFollowTheirTensor) {
  torch::NoGradGuard no_grad;
  torch::manual_seed(11);
  torch::set_num_threads(1);
  torch::Tensor weight = torch::randn({128, 128}) / std::sqrt(128.0);
  const torch::Tensor bias = torch::randn({128});
  const torch::Tensor x = torch::randn({2304, 128});
  auto expectTheProduct = [&](const torch::Tensor& rows, const torch::Tensor& w, const char* what) {
    const torch::Tensor got = oneDnnLinear(rows, w, bias, true);
    EXPECT_TRUE(torch::equal(got, libTorchs(rows, w.contiguous(), bias, true))) << what;
  };
  expectTheProduct(x, weight, "first call");
  expectTheProduct(x, weight, "second call, the kept conversion");
  weight.mul_(-0.5);  // in place: the same tensor and memory, a new version
  expectTheProduct(x, weight, "after an in-place change");
  weight.copy_(torch::randn({128, 128}));
  expectTheProduct(x, weight, "after copy_ into it");
  for (const int64_t rows : {1, 9, 20736}) expectTheProduct(torch::randn({rows, 128}), weight, "another row count");
  // Fresh tensors, one after another (the allocator hands the same memory back).
  for (int i = 0; i < 300; ++i) {
    const torch::Tensor fresh = torch::randn({128, 128});
    if (i % 50 == 0) expectTheProduct(x, fresh, "a fresh tensor");
    else (void)oneDnnLinear(x.narrow(0, 0, 16), fresh, bias, false);
  }
  // A view's weights (not contiguous) are converted at the call, as before.
  const torch::Tensor transposed = torch::randn({128, 128}).t();
  expectTheProduct(x, transposed, "a transposed weight");
}

TEST(OneDnnLinear, RefusesWhatItCannotMultiply) {
  torch::NoGradGuard no_grad;
  const torch::Tensor w = torch::randn({4, 3});
  EXPECT_THROW(oneDnnLinear(torch::randn({5, 2}), w, torch::Tensor(), false), pcl_gaml::InvalidInput);
  EXPECT_THROW(oneDnnLinear(torch::randn({3, 5}).t(), w, torch::Tensor(), false), pcl_gaml::InvalidInput);  // strided
  EXPECT_THROW(oneDnnLinear(torch::randn({5, 3}, torch::kDouble), w, torch::Tensor(), false), pcl_gaml::InvalidInput);
  EXPECT_THROW(oneDnnLinear(torch::randn({5, 3}), w, torch::randn({3}), false), pcl_gaml::InvalidInput);
  EXPECT_EQ(oneDnnLinear(torch::randn({0, 3}), w, torch::randn({4}), true).sizes(), (std::vector<int64_t>{0, 4}));
}
