#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vfa/types.h"

namespace vfa {

/// A box cut into bins_i equal bins along each dimension i: the discretisation of a continuous
/// state space that tabular Q-learning needs (paper section 5, "the state space can be
/// discretized"). Cells are numbered with the first dimension fastest (Eigen's column-major
/// order): index = b_0 + bins_0 * (b_1 + bins_1 * (b_2 + ...)), where b_i is the bin along i.
/// States outside the box belong to the nearest edge cell (clamped), so every finite state has a
/// cell. Immutable, hence thread-safe.
class UniformGrid {
 public:
  /// Cells a grid may have: index arithmetic stays far inside int64 and the count is a sane
  /// table size for any user (TabularQLearning applies its own, smaller memory cap).
  static constexpr std::int64_t kMaxCells = std::int64_t{1} << 40;

  /// @throws std::invalid_argument (naming UniformGrid()) if the box is invalid, any dimension
  /// has zero width, bins has a different size than the box, any bins_i < 1, or the product of
  /// the bins exceeds kMaxCells.
  UniformGrid(Box box, std::vector<int> bins);
  /// The same number of bins along every dimension.
  UniformGrid(Box box, int bins_per_dimension);

  int dim() const { return box_.dim(); }
  const Box& box() const { return box_; }
  const std::vector<int>& bins() const { return bins_; }
  std::int64_t num_cells() const { return num_cells_; }

  /// The bin of `state` along each dimension: floor((x_i - lower_i) / width_i * bins_i), clamped
  /// into [0, bins_i - 1] (the upper face belongs to the last bin).
  /// @throws std::invalid_argument if state has the wrong size or a non-finite entry.
  std::vector<int> BinsOf(CRef state) const;
  /// The cell index of `state` in [0, num_cells()). @throws as BinsOf.
  std::int64_t CellIndex(CRef state) const;
  /// The cell index of per-dimension bins. @throws std::invalid_argument on a wrong size or a
  /// bin outside [0, bins_i - 1].
  std::int64_t CellIndexOfBins(const std::vector<int>& bins) const;
  /// The per-dimension bins of a cell index. @throws std::invalid_argument if out of range.
  std::vector<int> BinsOfCell(std::int64_t cell) const;
  /// The centre of a cell. @throws std::invalid_argument if the index is out of range.
  Eigen::VectorXd CellCenter(std::int64_t cell) const;

 private:
  Box box_;
  std::vector<int> bins_;
  std::int64_t num_cells_ = 0;
};

}  // namespace vfa
