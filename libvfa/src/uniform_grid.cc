#include "vfa/uniform_grid.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "vfa/assert.h"

namespace vfa {

UniformGrid::UniformGrid(Box box, std::vector<int> bins) : box_(std::move(box)), bins_(std::move(bins)) {
  std::string error;
  VFA_THROW_UNLESS(box_.IsValid(&error), "UniformGrid(): invalid box: " << error);
  VFA_THROW_UNLESS(box_.dim() >= 1, "UniformGrid(): the box has dimension 0");
  VFA_THROW_UNLESS(static_cast<int>(bins_.size()) == box_.dim(),
                   "UniformGrid(): bins has size " << bins_.size() << ", the box has dimension "
                                                   << box_.dim());
  num_cells_ = 1;
  for (int i = 0; i < box_.dim(); ++i) {
    VFA_THROW_UNLESS(box_.upper(i) > box_.lower(i),
                     "UniformGrid(): dimension " << i << " has zero width (lower = upper = "
                                                 << box_.lower(i) << ")");
    VFA_THROW_UNLESS(bins_[i] >= 1,
                     "UniformGrid(): bins[" << i << "] is " << bins_[i] << ", expected >= 1");
    // Checked before multiplying, so the product never overflows.
    VFA_THROW_UNLESS(num_cells_ <= kMaxCells / bins_[i],
                     "UniformGrid(): more than " << kMaxCells << " cells");
    num_cells_ *= bins_[i];
  }
}

UniformGrid::UniformGrid(Box box, int bins_per_dimension)
    : UniformGrid(box, std::vector<int>(static_cast<size_t>(box.dim()), bins_per_dimension)) {}

std::vector<int> UniformGrid::BinsOf(CRef state) const {
  VFA_THROW_UNLESS(state.size() == dim(), "UniformGrid::BinsOf(): state has size "
                                              << state.size() << ", expected " << dim());
  VFA_THROW_UNLESS(state.allFinite(), "UniformGrid::BinsOf(): the state is not finite");
  std::vector<int> out(static_cast<size_t>(dim()));
  for (int i = 0; i < dim(); ++i) {
    const double fraction = (state(i) - box_.lower(i)) / (box_.upper(i) - box_.lower(i));
    // Clamp in floating point first, so a far-away state cannot overflow the int conversion.
    const double scaled = std::floor(std::min(std::max(fraction, 0.0), 1.0) * bins_[i]);
    out[i] = std::min(static_cast<int>(scaled), bins_[i] - 1);
  }
  return out;
}

std::int64_t UniformGrid::CellIndex(CRef state) const {
  VFA_THROW_UNLESS(state.size() == dim(), "UniformGrid::CellIndex(): state has size "
                                              << state.size() << ", expected " << dim());
  VFA_THROW_UNLESS(state.allFinite(), "UniformGrid::CellIndex(): the state is not finite");
  return CellIndexOfBins(BinsOf(state));
}

std::int64_t UniformGrid::CellIndexOfBins(const std::vector<int>& bins) const {
  VFA_THROW_UNLESS(static_cast<int>(bins.size()) == dim(),
                   "UniformGrid::CellIndexOfBins(): bins has size " << bins.size() << ", expected "
                                                                    << dim());
  std::int64_t index = 0;
  for (int i = dim() - 1; i >= 0; --i) {
    VFA_THROW_UNLESS(bins[i] >= 0 && bins[i] < bins_[i],
                     "UniformGrid::CellIndexOfBins(): bin " << bins[i] << " of dimension " << i
                                                            << " outside [0, " << bins_[i] - 1 << "]");
    index = index * bins_[i] + bins[i];
  }
  return index;
}

std::vector<int> UniformGrid::BinsOfCell(std::int64_t cell) const {
  VFA_THROW_UNLESS(cell >= 0 && cell < num_cells_, "UniformGrid::BinsOfCell(): cell "
                                                       << cell << " outside [0, " << num_cells_
                                                       << ")");
  std::vector<int> out(static_cast<size_t>(dim()));
  for (int i = 0; i < dim(); ++i) {
    out[i] = static_cast<int>(cell % bins_[i]);
    cell /= bins_[i];
  }
  return out;
}

Eigen::VectorXd UniformGrid::CellCenter(std::int64_t cell) const {
  VFA_THROW_UNLESS(cell >= 0 && cell < num_cells_, "UniformGrid::CellCenter(): cell "
                                                       << cell << " outside [0, " << num_cells_
                                                       << ")");
  const std::vector<int> b = BinsOfCell(cell);
  Eigen::VectorXd center(dim());
  for (int i = 0; i < dim(); ++i) {
    const double width = (box_.upper(i) - box_.lower(i)) / bins_[i];
    center(i) = box_.lower(i) + (b[i] + 0.5) * width;
  }
  return center;
}

}  // namespace vfa
