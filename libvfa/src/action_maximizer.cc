#include "vfa/action_maximizer.h"

#include "vfa/assert.h"

namespace vfa {

ActionChoice ActionMaximizer::Maximize(const ActionValue& q,
                                       const Eigen::VectorXd* previous_action) const {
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
