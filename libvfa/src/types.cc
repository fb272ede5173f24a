#include "vfa/types.h"

#include <utility>

#include "vfa/assert.h"

namespace vfa {

Box::Box(Eigen::VectorXd lower_corner, Eigen::VectorXd upper_corner)
    : lower(std::move(lower_corner)), upper(std::move(upper_corner)) {}

bool Box::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (lower.size() != upper.size()) return fail("lower and upper have different sizes");
  if (!lower.allFinite() || !upper.allFinite()) return fail("corners must be finite");
  if ((lower.array() > upper.array()).any()) return fail("lower exceeds upper in some dimension");
  return true;
}

bool Box::Contains(CRef x) const {
  return x.size() == lower.size() && (x.array() >= lower.array()).all() &&
         (x.array() <= upper.array()).all();
}

Eigen::VectorXd Box::Clamp(CRef x) const {
  VFA_THROW_UNLESS(x.size() == lower.size(),
                   "Box::Clamp(): x has size " << x.size() << ", expected " << lower.size());
  return x.cwiseMax(lower).cwiseMin(upper);
}

}  // namespace vfa
