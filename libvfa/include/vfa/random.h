#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "vfa/types.h"

namespace vfa {

/// vfa's generator: explicit, seeded, passed by pointer (no global RNG).
using Rng = std::mt19937_64;

/// A uniform double in [0, 1) from the top 53 bits of one draw. Unlike
/// std::uniform_real_distribution, the transform is fixed, so a seed gives the same numbers with
/// every standard library.
/// The generator of trial (episode) `index` of a seeded run: std::seed_seq{seed low, seed high,
/// index[, stream]}, so each trial's randomness depends only on (seed, index, stream), not on the
/// order or thread in which trials run. `stream` separates independent uses within one trial
/// (e.g. the world and the policy); without it the sequence has three words (kept, so existing
/// results stay reproducible).
Rng TrialRng(std::uint64_t seed, std::uint64_t index);
Rng TrialRng(std::uint64_t seed, std::uint64_t index, std::uint32_t stream);

inline double Uniform01(Rng* rng) { return static_cast<double>((*rng)() >> 11) * 0x1.0p-53; }

/// A uniform double in [lower, upper).
inline double Uniform(double lower, double upper, Rng* rng) {
  return lower + (upper - lower) * Uniform01(rng);
}

/// `count` points uniform in `box`, one per column (box.dim() x count).
/// @throws std::invalid_argument if the box is invalid or count < 0.
Eigen::MatrixXd UniformPoints(const Box& box, int count, Rng* rng);

}  // namespace vfa
