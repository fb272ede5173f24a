// The only translation unit that includes SUNDIALS headers (pimpl, STYLE.md section 1).
#include "vfa/dynamics/cvode_integrator.h"

#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "vfa/assert.h"

namespace vfa::dynamics {
namespace {

// Custom deleters so that every SUNDIALS object lives in a unique_ptr.
struct ContextDeleter {
  void operator()(SUNContext context) const { SUNContext_Free(&context); }
};
struct VectorDeleter {
  void operator()(N_Vector vector) const { N_VDestroy(vector); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix matrix) const { SUNMatDestroy(matrix); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver solver) const { SUNLinSolFree(solver); }
};
struct CvodeMemoryDeleter {
  void operator()(void* memory) const { CVodeFree(&memory); }
};

using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using CvodeMemoryPtr = std::unique_ptr<void, CvodeMemoryDeleter>;

// CVODE's name for a return flag; CVodeGetReturnFlagName returns malloc'ed memory.
std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string result = name != nullptr ? name : "unknown flag";
  std::free(name);
  return result;
}

// The data the right-hand side trampoline sees.
struct UserData {
  const ContinuousDynamics* model = nullptr;
  Eigen::VectorXd input;
  std::exception_ptr exception;  // Anything thrown in the RHS, rethrown after CVode returns.
  std::string last_error;        // The last message CVODE's error handler produced.
};

// Nothing throws through CVODE: exceptions are kept and reported as an unrecoverable failure.
int RightHandSide(realtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<UserData*>(user_data);
  try {
    const auto n = static_cast<Eigen::Index>(N_VGetLength_Serial(y));
    Eigen::Map<const Eigen::VectorXd> state(N_VGetArrayPointer_Serial(y), n);
    Eigen::Map<Eigen::VectorXd> derivatives(N_VGetArrayPointer_Serial(ydot), n);
    if (!data->model->CalcDerivatives(state, data->input, derivatives)) return 1;  // retry smaller
    return derivatives.allFinite() ? 0 : 1;
  } catch (...) {
    data->exception = std::current_exception();
    return -1;
  }
}

// Keeps CVODE's messages instead of printing them to stderr.
void ErrorHandler(int /*error_code*/, const char* module, const char* function, char* message,
                  void* user_data) {
  auto* data = static_cast<UserData*>(user_data);
  std::ostringstream out;
  out << (module != nullptr ? module : "") << "::" << (function != nullptr ? function : "")
      << ": " << (message != nullptr ? message : "");
  data->last_error = out.str();
}

void ThrowOnFlag(int flag, const char* call) {
  if (flag < 0) {
    throw std::runtime_error(std::string("CvodeIntegrator::CvodeIntegrator(): ") + call +
                             " failed with " + FlagName(flag));
  }
}

}  // namespace

struct CvodeIntegrator::Impl {
  Impl(int size, Options opts) : state_size(size), options(std::move(opts)) {
    SUNContext raw_context = nullptr;
    if (SUNContext_Create(nullptr, &raw_context) != 0 || raw_context == nullptr) {
      throw std::runtime_error("CvodeIntegrator::CvodeIntegrator(): SUNContext_Create failed");
    }
    context.reset(raw_context);
    y.reset(N_VNew_Serial(state_size, context.get()));
    matrix.reset(SUNDenseMatrix(state_size, state_size, context.get()));
    if (!y || !matrix) {
      throw std::runtime_error("CvodeIntegrator::CvodeIntegrator(): SUNDIALS allocation failed");
    }
    linear_solver.reset(SUNLinSol_Dense(y.get(), matrix.get(), context.get()));
    memory.reset(CVodeCreate(options.method == Method::kBdf ? CV_BDF : CV_ADAMS, context.get()));
    if (!linear_solver || !memory) {
      throw std::runtime_error("CvodeIntegrator::CvodeIntegrator(): SUNDIALS allocation failed");
    }
    N_VConst(0.0, y.get());
    ThrowOnFlag(CVodeInit(memory.get(), RightHandSide, 0.0, y.get()), "CVodeInit");
    ThrowOnFlag(CVodeSetUserData(memory.get(), &user_data), "CVodeSetUserData");
    ThrowOnFlag(CVodeSetErrHandlerFn(memory.get(), ErrorHandler, &user_data),
                "CVodeSetErrHandlerFn");
    ThrowOnFlag(CVodeSStolerances(memory.get(), options.relative_tolerance,
                                  options.absolute_tolerance),
                "CVodeSStolerances");
    ThrowOnFlag(CVodeSetMaxNumSteps(memory.get(), options.max_internal_steps),
                "CVodeSetMaxNumSteps");
    ThrowOnFlag(CVodeSetLinearSolver(memory.get(), linear_solver.get(), matrix.get()),
                "CVodeSetLinearSolver");
  }

  int state_size;
  Options options;
  UserData user_data;
  long last_num_steps = -1;
  // Declaration order is destruction order reversed: the memory goes first, the context last.
  ContextPtr context;
  VectorPtr y;
  MatrixPtr matrix;
  LinearSolverPtr linear_solver;
  CvodeMemoryPtr memory;
};

bool CvodeIntegrator::Options::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(relative_tolerance > 0 && std::isfinite(relative_tolerance))) {
    out << "relative_tolerance is " << relative_tolerance << ", expected finite and > 0";
  } else if (!(absolute_tolerance > 0 && std::isfinite(absolute_tolerance))) {
    out << "absolute_tolerance is " << absolute_tolerance << ", expected finite and > 0";
  } else if (max_internal_steps < 1) {
    out << "max_internal_steps is " << max_internal_steps << ", expected >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

CvodeIntegrator::CvodeIntegrator(int state_size) : CvodeIntegrator(state_size, Options()) {}

CvodeIntegrator::CvodeIntegrator(int state_size, Options options) {
  VFA_THROW_UNLESS(state_size >= 1, "CvodeIntegrator::CvodeIntegrator(): state_size is "
                                        << state_size << ", expected >= 1");
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error),
                   "CvodeIntegrator::CvodeIntegrator(): invalid options: " << error);
  impl_ = std::make_unique<Impl>(state_size, std::move(options));
}

CvodeIntegrator::CvodeIntegrator(const CvodeIntegrator& other)
    : CvodeIntegrator(other.impl_->state_size, other.impl_->options) {}

CvodeIntegrator& CvodeIntegrator::operator=(const CvodeIntegrator& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(other.impl_->state_size, other.impl_->options);
  return *this;
}

CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator::~CvodeIntegrator() = default;

int CvodeIntegrator::state_size() const { return impl_->state_size; }
const CvodeIntegrator::Options& CvodeIntegrator::options() const { return impl_->options; }
long CvodeIntegrator::last_num_internal_steps() const { return impl_->last_num_steps; }

StepStatus CvodeIntegrator::Integrate(const ContinuousDynamics& model, CRef u, double duration,
                                      Eigen::VectorXd* x) {
  VFA_THROW_UNLESS(x != nullptr, "CvodeIntegrator::Integrate(): x is null");
  VFA_THROW_UNLESS(x->size() == impl_->state_size && model.state_size() == impl_->state_size,
                   "CvodeIntegrator::Integrate(): x has size " << x->size() << " and the model "
                       << model.state_size() << ", expected " << impl_->state_size);
  VFA_THROW_UNLESS(u.size() == model.input_size(), "CvodeIntegrator::Integrate(): u has size "
                                                       << u.size() << ", expected "
                                                       << model.input_size());
  VFA_THROW_UNLESS(std::isfinite(duration),
                   "CvodeIntegrator::Integrate(): duration is not finite");
  if (duration == 0.0) return {true, ""};
  Impl& impl = *impl_;
  impl.user_data.model = &model;
  impl.user_data.input = u;
  impl.user_data.exception = nullptr;
  impl.user_data.last_error.clear();
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer_Serial(impl.y.get()), impl.state_size) = *x;

  // Reinitialise (not recreate) per call, and stop exactly at the end so that no interpolation
  // error enters the result.
  int flag = CVodeReInit(impl.memory.get(), 0.0, impl.y.get());
  if (flag >= 0) flag = CVodeSetStopTime(impl.memory.get(), duration);
  realtype t_reached = 0.0;
  if (flag >= 0) flag = CVode(impl.memory.get(), duration, impl.y.get(), &t_reached, CV_NORMAL);
  long num_steps = -1;
  CVodeGetNumSteps(impl.memory.get(), &num_steps);
  impl.last_num_steps = num_steps;
  if (impl.user_data.exception) std::rethrow_exception(impl.user_data.exception);
  if (flag < 0) {
    std::string message = "CVODE failed with " + FlagName(flag) + " at t = " +
                          std::to_string(t_reached) + " of " + std::to_string(duration);
    if (!impl.user_data.last_error.empty()) message += " (" + impl.user_data.last_error + ")";
    return {false, message};
  }
  *x = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer_Serial(impl.y.get()),
                                         impl.state_size);
  return {true, ""};
}

std::string ToString(CvodeIntegrator::Method method) {
  switch (method) {
    case CvodeIntegrator::Method::kBdf:
      return "bdf";
    case CvodeIntegrator::Method::kAdams:
      return "adams";
  }
  return "unknown";
}

bool FromString(std::string_view name, CvodeIntegrator::Method* method) {
  VFA_THROW_UNLESS(method != nullptr, "FromString(): method is null");
  if (name == "bdf") {
    *method = CvodeIntegrator::Method::kBdf;
  } else if (name == "adams") {
    *method = CvodeIntegrator::Method::kAdams;
  } else {
    return false;
  }
  return true;
}

}  // namespace vfa::dynamics
