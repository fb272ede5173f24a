#pragma once

// Small systems with known inverses, shared by the backward exploration tests.

#include <memory>

#include <Eigen/Core>

#include "vfa/backward_exploration.h"
#include "vfa/dynamics.h"

namespace vfa::testing_systems {

// x+ = x + a (any dimension): P- is x = x+ - a, so labels and geometry are known by hand.
// Predecessors beyond `no_predecessor_beyond` (first coordinate) do not exist.
class ShiftDynamics final : public Dynamics {
 public:
  ShiftDynamics(int dim, double action_low, double action_high, double no_predecessor_beyond = 1e300)
      : Dynamics(dim, dim, 1.0,
                 Box(Eigen::VectorXd::Constant(dim, action_low),
                     Eigen::VectorXd::Constant(dim, action_high))),
        limit_(no_predecessor_beyond) {}
  std::unique_ptr<Dynamics> Clone() const override {
    return std::make_unique<ShiftDynamics>(*this);
  }

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next) const override {
    *next = state + action;
  }
  bool DoCanStepBack() const override { return true; }
  StepBackResult DoStepBack(CRef next, CRef action, Eigen::VectorXd* state) const override {
    if (next(0) - action(0) > limit_) return {false, "no predecessor"};
    *state = next - action;
    return {true, ""};
  }
  double limit_;
};

class ForwardOnly final : public Dynamics {
 public:
  ForwardOnly() : Dynamics(1, 1, 1.0, Box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1))) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<ForwardOnly>(); }

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next) const override {
    *next = state + action;
  }
};

// 2-D "height and vertical speed": x = (h, v), x+ = (h + v+, v + a), a in [-1, 1].
class Fall final : public Dynamics {
 public:
  Fall() : Dynamics(2, 1, 1.0, Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Ones(1))) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<Fall>(); }

 private:
  void DoStep(CRef z, CRef a, Eigen::VectorXd* next) const override {
    next->resize(2);
    (*next)(1) = z(1) + a(0);
    (*next)(0) = z(0) + (*next)(1);
  }
  bool DoCanStepBack() const override { return true; }
  StepBackResult DoStepBack(CRef next, CRef a, Eigen::VectorXd* z) const override {
    z->resize(2);
    (*z)(0) = next(0) - next(1);
    (*z)(1) = next(1) - a(0);
    return {true, ""};
  }
};

BackwardExploration::TargetSampler AtOrigin(int dim) {
  return [dim](Rng*) { return Eigen::VectorXd::Zero(dim).eval(); };
}

}  // namespace vfa::testing_systems
