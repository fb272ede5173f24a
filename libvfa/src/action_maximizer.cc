#include "vfa/action_maximizer.h"

#include <cmath>
#include <vector>

#include "vfa/assert.h"

namespace vfa {

void ActionValue::Values(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const {
  VFA_THROW_UNLESS(values != nullptr, "ActionValue::Values(): values is null");
  const Box& bounds = action_bounds();
  VFA_THROW_UNLESS(actions.rows() == bounds.dim(), "ActionValue::Values(): actions have "
                                                       << actions.rows() << " rows, expected "
                                                       << bounds.dim());
  const Eigen::Index k = actions.cols();
  values->resize(k);
  std::vector<Eigen::Index> admissible;
  admissible.reserve(k);
  for (Eigen::Index j = 0; j < k; ++j) {
    if (actions.col(j).allFinite() && bounds.Contains(actions.col(j))) admissible.push_back(j);
  }
  if (static_cast<Eigen::Index>(admissible.size()) == k) {
    DoValues(actions, values);
  } else {
    // Rare path (maximisers only generate admissible actions): evaluate the admissible subset.
    values->setConstant(kUndefined);
    if (!admissible.empty()) {
      Eigen::MatrixXd subset(actions.rows(), static_cast<Eigen::Index>(admissible.size()));
      for (size_t i = 0; i < admissible.size(); ++i) subset.col(i) = actions.col(admissible[i]);
      Eigen::VectorXd subset_values(subset.cols());
      DoValues(subset, &subset_values);
      for (size_t i = 0; i < admissible.size(); ++i) (*values)(admissible[i]) = subset_values(i);
    }
  }
  for (Eigen::Index j = 0; j < k; ++j) {
    if (!std::isfinite((*values)(j))) (*values)(j) = kUndefined;
  }
}

bool ActionValue::ValueAndGradient(CRef action, double* value, Eigen::VectorXd* gradient) const {
  VFA_THROW_UNLESS(value != nullptr && gradient != nullptr,
                   "ActionValue::ValueAndGradient(): an output is null");
  const Box& bounds = action_bounds();
  VFA_THROW_UNLESS(action.size() == bounds.dim(), "ActionValue::ValueAndGradient(): action has size "
                                                      << action.size() << ", expected "
                                                      << bounds.dim());
  gradient->resize(bounds.dim());
  *value = kUndefined;
  if (!action.allFinite() || !bounds.Contains(action)) return false;
  double v = kUndefined;
  if (!DoValueAndGradient(action, &v, gradient) || !std::isfinite(v) || !gradient->allFinite()) {
    return false;
  }
  *value = v;
  return true;
}

ActionChoice ActionMaximizer::Maximize(const ActionValue& q,
                                       const Eigen::VectorXd* previous_action) const {
  std::string error;
  VFA_THROW_UNLESS(q.action_bounds().IsValid(&error),
                   "ActionMaximizer::Maximize(): invalid action bounds: " << error);
  VFA_THROW_UNLESS(q.action_size() >= 1,
                   "ActionMaximizer::Maximize(): the action space has dimension 0");
  if (previous_action != nullptr) {
    VFA_THROW_UNLESS(previous_action->size() == q.action_size(),
                     "ActionMaximizer::Maximize(): previous action has size "
                         << previous_action->size() << ", expected " << q.action_size());
    VFA_THROW_UNLESS(previous_action->allFinite(),
                     "ActionMaximizer::Maximize(): previous action is not finite");
    VFA_THROW_UNLESS(q.action_bounds().Contains(*previous_action),
                     "ActionMaximizer::Maximize(): previous action is outside the action bounds");
  }
  return DoMaximize(q, previous_action);
}

}  // namespace vfa
