#pragma once
/// \file rng.h
/// A small deterministic random generator. std::uniform_*_distribution differ between
/// standard libraries, so the generator draws its own numbers to make datasets
/// byte-identical for a given seed on every platform.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>

namespace pcl_gaml::synth {

/// SplitMix64 step: a good 64-bit mixer, used both to seed and to combine keys.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Combines several keys (seed, scene id, ...) into one seed.
///   std::uint64_t s = hashSeed({seed, scene_id, im_id});
inline std::uint64_t hashSeed(std::initializer_list<std::uint64_t> keys) {
  std::uint64_t h = 0x243F6A8885A308D3ull;
  for (std::uint64_t k : keys) h = mix64(h ^ mix64(k));
  return h;
}

/// FNV-1a of a string, so category names can be part of a seed.
inline std::uint64_t hashString(const std::string& s) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001B3ull;
  return h;
}

/// xorshift64* generator with its own uniform / normal / integer draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(mix64(seed) | 1ull) {}

  std::uint64_t next() {
    state_ ^= state_ >> 12;
    state_ ^= state_ << 25;
    state_ ^= state_ >> 27;
    return state_ * 0x2545F4914F6CDD1Dull;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  float uniformf(float lo, float hi) { return static_cast<float>(uniform(lo, hi)); }
  /// Uniform integer in [lo, hi] (inclusive).
  int integer(int lo, int hi) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return uniform() < p; }
  /// Standard normal (Box-Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace pcl_gaml::synth
