#include "vfa/random.h"

#include "vfa/assert.h"

namespace vfa {

Rng TrialRng(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq seeds{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(index)};
  return Rng(seeds);
}

Rng TrialRng(std::uint64_t seed, std::uint64_t index, std::uint32_t stream) {
  std::seed_seq seeds{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(index), stream};
  return Rng(seeds);
}

Eigen::MatrixXd UniformPoints(const Box& box, int count, Rng* rng) {
  std::string error;
  VFA_THROW_UNLESS(box.IsValid(&error), "UniformPoints(): invalid box: " << error);
  VFA_THROW_UNLESS(count >= 0, "UniformPoints(): count is " << count << ", expected >= 0");
  VFA_THROW_UNLESS(rng != nullptr, "UniformPoints(): rng is null");
  Eigen::MatrixXd points(box.dim(), count);
  for (int j = 0; j < count; ++j) {
    for (int k = 0; k < box.dim(); ++k) points(k, j) = Uniform(box.lower(k), box.upper(k), rng);
  }
  return points;
}

}  // namespace vfa
