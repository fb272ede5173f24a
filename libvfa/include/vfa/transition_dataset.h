#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "vfa/types.h"

namespace vfa {

/// Recorded transitions (z_k, a_k) -> z'_k of a Dynamics, one per column: the training data of
/// the learned projections P+ ((z, a) -> z') and P- ((z', a) -> z). Also carries the time step
/// and action bounds of the model that produced it, so a projection trained on it can act as a
/// Dynamics with the same contract.
///
/// CSV format (Save/Load): line 1 is a metadata comment
///   `# vfa-transitions 1 state_size S action_size A time_step H action_lower L.. action_upper U..`
/// line 2 the header `z0,..,z{S-1},a0,..,a{A-1},next_z0,..,next_z{S-1}`, then one row per
/// transition. Numbers are written in shortest round-trip form, so Load(Save(d)) == d exactly.
/// Units are whatever the Dynamics uses (SI for the aircraft).
class TransitionDataset {
 public:
  /// An empty data set. @throws std::invalid_argument if a size is < 1, time_step is not
  /// finite and > 0, or the bounds are invalid or of the wrong dimension.
  TransitionDataset(int state_size, int action_size, double time_step, Box action_bounds);

  int state_size() const { return state_size_; }
  int action_size() const { return action_size_; }
  double time_step() const { return time_step_; }
  const Box& action_bounds() const { return action_bounds_; }
  int size() const { return size_; }

  /// Appends one transition. @throws std::invalid_argument on a size mismatch or non-finite data.
  void Add(CRef state, CRef action, CRef next_state);
  /// Reserves room for `count` transitions in total.
  void Reserve(int count);

  /// state_size x size(), action_size x size(), state_size x size().
  Eigen::Ref<const Eigen::MatrixXd> states() const { return states_.leftCols(size_); }
  Eigen::Ref<const Eigen::MatrixXd> actions() const { return actions_.leftCols(size_); }
  Eigen::Ref<const Eigen::MatrixXd> next_states() const { return next_states_.leftCols(size_); }

  /// The transitions at `indices` (in that order). @throws on an index out of range.
  TransitionDataset Subset(const std::vector<int>& indices) const;

  /// Writes the CSV atomically. @throws std::runtime_error naming the path on an I/O failure.
  void Save(const std::string& path) const;
  /// @throws std::runtime_error "TransitionDataset::Load(): <path>: line N: <problem>" on a
  /// missing file, a bad metadata or header line, a wrong field count or a non-number.
  static TransitionDataset Load(const std::string& path);
  std::string ToCsv() const;
  static TransitionDataset FromCsv(const std::string& text, const std::string& source);

 private:
  int state_size_;
  int action_size_;
  double time_step_;
  Box action_bounds_;
  int size_ = 0;  // Columns in use; the matrices grow geometrically.
  Eigen::MatrixXd states_, actions_, next_states_;
};

}  // namespace vfa
