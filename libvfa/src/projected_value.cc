#include "vfa/projected_value.h"

#include <cmath>
#include <utility>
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

void ProjectedValue::set_local(const RbfNetwork* local, const Box& region) {
  VFA_THROW_UNLESS(local == nullptr || (local->dim() == value_function_.dim() &&
                                        region.dim() == value_function_.dim()),
                   "ProjectedValue::set_local(): the local network or region has the wrong size");
  local_ = local;
  local_region_ = local != nullptr ? region : Box();
}

void ProjectedValue::set_terminal(TerminalTest terminal, double gamma) {
  VFA_THROW_UNLESS(gamma > 0.0 && gamma <= 1.0,
                   "ProjectedValue::set_terminal(): gamma is " << gamma << ", expected in (0, 1]");
  terminal_ = std::move(terminal);
  gamma_ = terminal_ ? gamma : 1.0;  // without a test, q is plain V on both paths
}

void ProjectedValue::BackUp(const Eigen::MatrixXd& successors, Eigen::VectorXd* values) const {
  if (!terminal_) return;
  for (Eigen::Index j = 0; j < successors.cols(); ++j) {
    if (!successors.col(j).allFinite()) continue;  // failed steps stay kUndefined
    double reward = 0.0;
    (*values)(j) = terminal_(successors.col(j), &reward) ? reward : gamma_ * (*values)(j);
  }
}

void ProjectedValue::DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const {
  Eigen::MatrixXd successors;
  dynamics_.StepMany(state_, actions, &successors);
  ComputeValues(successors, values);
  BackUp(successors, values);
}

void ProjectedValue::ComputeValues(const Eigen::MatrixXd& successors,
                                   Eigen::VectorXd* values) const {
  // RbfNetwork::EvaluateBatch rejects non-finite points, so failed steps are left out of the
  // batch (the common case is that none failed, and the batch is evaluated in place).
  std::vector<Eigen::Index> computed;
  computed.reserve(successors.cols());
  for (Eigen::Index j = 0; j < successors.cols(); ++j) {
    if (successors.col(j).allFinite()) computed.push_back(j);
  }
  if (local_ != nullptr) {
    // Split the batch: successors inside the local region use the truncated network.
    std::vector<Eigen::Index> inside, outside;
    for (Eigen::Index j : computed) {
      (local_region_.Contains(successors.col(j)) ? inside : outside).push_back(j);
    }
    values->setConstant(kUndefined);
    for (const auto* group : {&inside, &outside}) {
      if (group->empty()) continue;
      Eigen::MatrixXd points(successors.rows(), static_cast<Eigen::Index>(group->size()));
      for (size_t i = 0; i < group->size(); ++i) points.col(i) = successors.col((*group)[i]);
      Eigen::VectorXd group_values;
      (group == &inside ? *local_ : value_function_).EvaluateBatch(points, &group_values);
      for (size_t i = 0; i < group->size(); ++i) (*values)((*group)[i]) = group_values(i);
    }
    return;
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
  double reward = 0.0;
  if (terminal_ && terminal_(successor, &reward)) {
    *value = reward;
    gradient->setZero(jacobian.cols());
    return true;
  }
  const RbfNetwork& v =
      local_ != nullptr && local_region_.Contains(successor) ? *local_ : value_function_;
  *value = gamma_ * v.Evaluate(successor);
  gradient->noalias() = gamma_ * (jacobian.transpose() * v.Gradient(successor));
  return true;
}

}  // namespace vfa
