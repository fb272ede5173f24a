#include "vfa/projected_value.h"

#include <vector>

#include "vfa/assert.h"

namespace vfa {

ProjectedValue::ProjectedValue(const Dynamics& dynamics, const RbfNetwork& value_function,
                               const Eigen::VectorXd& state)
    : dynamics_(dynamics), value_function_(value_function) {
  VFA_THROW_UNLESS(value_function.dim() == dynamics.state_size(),
                   "ProjectedValue::ProjectedValue(): the value function has dimension "
                       << value_function.dim() << ", the model's state has size "
                       << dynamics.state_size());
  set_state(state);
}

void ProjectedValue::set_state(const Eigen::VectorXd& state) {
  VFA_THROW_UNLESS(state.size() == dynamics_.state_size(),
                   "ProjectedValue::set_state(): state has size " << state.size() << ", expected "
                                                                  << dynamics_.state_size());
  VFA_THROW_UNLESS(state.allFinite(), "ProjectedValue::set_state(): state is not finite");
  state_ = state;
}

void ProjectedValue::DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const {
  Eigen::MatrixXd successors;
  dynamics_.StepMany(state_, actions, &successors);
  // RbfNetwork::EvaluateBatch rejects non-finite points, so failed steps are left out of the
  // batch (the common case is that none failed, and the batch is evaluated in place).
  std::vector<Eigen::Index> computed;
  computed.reserve(actions.cols());
  for (Eigen::Index j = 0; j < successors.cols(); ++j) {
    if (successors.col(j).allFinite()) computed.push_back(j);
  }
  if (static_cast<Eigen::Index>(computed.size()) == successors.cols()) {
    value_function_.EvaluateBatch(successors, values);
    return;
  }
  values->setConstant(kUndefined);
  if (computed.empty()) return;
  Eigen::MatrixXd finite(successors.rows(), static_cast<Eigen::Index>(computed.size()));
  for (size_t i = 0; i < computed.size(); ++i) finite.col(i) = successors.col(computed[i]);
  Eigen::VectorXd finite_values;
  value_function_.EvaluateBatch(finite, &finite_values);
  for (size_t i = 0; i < computed.size(); ++i) (*values)(computed[i]) = finite_values(i);
}

bool ProjectedValue::DoValueAndGradient(CRef action, double* value,
                                        Eigen::VectorXd* gradient) const {
  Eigen::VectorXd successor;
  Eigen::MatrixXd jacobian;  // state_size x action_size
  const StepStatus status =
      dynamics_.StepWithActionJacobian(state_, action, &successor, &jacobian);
  if (!status.ok || !successor.allFinite() || !jacobian.allFinite()) return false;
  *value = value_function_.Evaluate(successor);
  gradient->noalias() = jacobian.transpose() * value_function_.Gradient(successor);
  return true;
}

}  // namespace vfa
