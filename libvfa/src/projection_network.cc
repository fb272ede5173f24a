#include "vfa/projection_network.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "mlp_text.h"
#include "vfa/assert.h"
#include "vfa/atomic_file.h"
#include "vfa/mlp_fit_objective.h"

namespace vfa {
namespace {

constexpr char kMagic[] = "vfa-projection";
// Version 2 adds the `action_coupling` line; a network without coupling is still written as
// version 1, so such files read in older builds too.
constexpr int kVersion = 2;
constexpr long long kMaxSize = 1 << 16;  // Bounds a corrupt header's allocation.

void AppendVector(std::ostringstream* out, const Eigen::VectorXd& v) {
  for (Eigen::Index k = 0; k < v.size(); ++k) *out << ' ' << internal::FormatDouble(v(k));
}

Eigen::VectorXd ReadVector(internal::LineReader* reader, const char* key, int size) {
  const std::vector<double> values = reader->ExpectDoubles(key, size);
  return Eigen::Map<const Eigen::VectorXd>(values.data(), size);
}

}  // namespace

std::string ToString(ProjectionNetwork::Direction direction) {
  return direction == ProjectionNetwork::Direction::kForward ? "forward" : "inverse";
}

ProjectionNetwork::Direction ProjectionDirectionFromString(std::string_view name) {
  if (name == "forward") return ProjectionNetwork::Direction::kForward;
  VFA_THROW_UNLESS(name == "inverse", "ProjectionDirectionFromString(): unknown direction '"
                                          << name << "', expected forward or inverse");
  return ProjectionNetwork::Direction::kInverse;
}

bool ProjectionNetwork::TrainingOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (hidden_layers.empty()) out << "hidden_layers is empty, expected >= 1 hidden layer";
  for (std::size_t l = 0; l < hidden_layers.size(); ++l) {
    if (hidden_layers[l] < 1) {
      out << "hidden_layers[" << l << "] is " << hidden_layers[l] << ", expected >= 1";
      break;
    }
  }
  if (out.str().empty() && !known_action_coupling.allFinite()) {
    out << "known_action_coupling is not finite";
  }
  if (out.str().empty()) return true;
  if (error != nullptr) *error = out.str();
  return false;
}

ProjectionNetwork::ProjectionNetwork(Direction direction, double time_step, Box action_bounds,
                                     Box domain, Mlp mlp)
    : ProjectionNetwork(direction, time_step, std::move(action_bounds), std::move(domain),
                        std::move(mlp), Eigen::MatrixXd()) {}

ProjectionNetwork::ProjectionNetwork(Direction direction, double time_step, Box action_bounds,
                                     Box domain, Mlp mlp, Eigen::MatrixXd action_coupling)
    : direction_(direction),
      state_size_(mlp.output_size()),
      action_size_(mlp.input_size() - mlp.output_size()),
      time_step_(time_step),
      action_bounds_(std::move(action_bounds)),
      domain_(std::move(domain)),
      mlp_(std::move(mlp)),
      action_coupling_(std::move(action_coupling)) {
  VFA_THROW_UNLESS(action_size_ >= 1,
                   "ProjectionNetwork::ProjectionNetwork(): the MLP maps "
                       << mlp_.input_size() << " -> " << mlp_.output_size()
                       << ", expected (state_size + action_size) -> state_size");
  VFA_THROW_UNLESS(std::isfinite(time_step_) && time_step_ > 0,
                   "ProjectionNetwork::ProjectionNetwork(): time_step must be finite and > 0");
  std::string error;
  VFA_THROW_UNLESS(action_bounds_.IsValid(&error) && action_bounds_.dim() == action_size_,
                   "ProjectionNetwork::ProjectionNetwork(): action bounds must be a valid box of "
                   "dimension " << action_size_ << " " << error);
  VFA_THROW_UNLESS(domain_.IsValid(&error) && domain_.dim() == state_size_,
                   "ProjectionNetwork::ProjectionNetwork(): the domain must be a valid box of "
                   "dimension " << state_size_ << " " << error);
  if (action_coupling_.size() == 0) action_coupling_.setZero(state_size_, action_size_);
  VFA_THROW_UNLESS(action_coupling_.rows() == state_size_ && action_coupling_.cols() == action_size_,
                   "ProjectionNetwork::ProjectionNetwork(): the action coupling is "
                       << action_coupling_.rows() << " x " << action_coupling_.cols()
                       << ", expected " << state_size_ << " x " << action_size_ << " or empty");
  VFA_THROW_UNLESS(action_coupling_.allFinite(),
                   "ProjectionNetwork::ProjectionNetwork(): the action coupling is not finite");
}

void ProjectionNetwork::MakeTrainingPairs(const TransitionDataset& data, Direction direction,
                                          Eigen::MatrixXd* inputs, Eigen::MatrixXd* targets) {
  VFA_THROW_UNLESS(inputs != nullptr && targets != nullptr,
                   "ProjectionNetwork::MakeTrainingPairs(): an output is null");
  const bool forward = direction == Direction::kForward;
  const Eigen::Ref<const Eigen::MatrixXd> from = forward ? data.states() : data.next_states();
  const Eigen::Ref<const Eigen::MatrixXd> to = forward ? data.next_states() : data.states();
  inputs->resize(data.state_size() + data.action_size(), data.size());
  inputs->topRows(data.state_size()) = from;
  inputs->bottomRows(data.action_size()) = data.actions();
  *targets = to - from;
}

ProjectionNetwork ProjectionNetwork::Train(const TransitionDataset& data, Direction direction,
                                           const TrainingOptions& options, const Trainer& trainer,
                                           TrainerSummary* summary) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error),
                   "ProjectionNetwork::Train(): invalid options: " << error);
  VFA_THROW_UNLESS(data.size() >= 1, "ProjectionNetwork::Train(): the data set is empty");
  Eigen::MatrixXd inputs, targets;
  MakeTrainingPairs(data, direction, &inputs, &targets);
  Eigen::MatrixXd coupling;
  if (options.known_action_coupling.size() != 0) {
    VFA_THROW_UNLESS(options.known_action_coupling.rows() == data.state_size() &&
                         options.known_action_coupling.cols() == data.action_size(),
                     "ProjectionNetwork::Train(): known_action_coupling is "
                         << options.known_action_coupling.rows() << " x "
                         << options.known_action_coupling.cols() << ", expected "
                         << data.state_size() << " x " << data.action_size());
    coupling = direction == Direction::kForward ? options.known_action_coupling
                                                : Eigen::MatrixXd(-options.known_action_coupling);
    targets -= coupling * data.actions();
  }
  Mlp::Options mlp_options;
  mlp_options.layer_sizes = {data.state_size() + data.action_size()};
  for (int size : options.hidden_layers) mlp_options.layer_sizes.push_back(size);
  mlp_options.layer_sizes.push_back(data.state_size());
  mlp_options.hidden_activation = options.hidden_activation;
  mlp_options.output_activation = Activation::kLinear;
  Mlp mlp(mlp_options);
  // A dimension that never changes (or never varies) must not be divided by ~0: floor the
  // scales at 1e-9 of the largest one (relative, so units do not matter).
  mlp.FitNormalization(inputs, targets, 1e-300);
  const double floor_in = 1e-9 * mlp.input_scale().maxCoeff();
  const double floor_out = 1e-9 * mlp.output_scale().maxCoeff();
  mlp.set_input_normalization(mlp.input_offset(), mlp.input_scale().cwiseMax(floor_in));
  mlp.set_output_normalization(mlp.output_offset(), mlp.output_scale().cwiseMax(floor_out));
  Rng rng(options.seed);
  mlp.Initialize(&rng);
  Eigen::VectorXd theta = mlp.parameters();
  const MlpFitObjective objective(mlp, std::move(inputs), std::move(targets));
  TrainerSummary result = trainer.Train(objective, &theta);
  if (result.IsUsable() && theta.allFinite()) mlp.set_parameters(theta);
  if (summary != nullptr) *summary = std::move(result);
  const Eigen::Ref<const Eigen::MatrixXd> from =
      direction == Direction::kForward ? data.states() : data.next_states();
  Box domain(from.rowwise().minCoeff(), from.rowwise().maxCoeff());
  return ProjectionNetwork(direction, data.time_step(), data.action_bounds(), std::move(domain),
                           std::move(mlp), std::move(coupling));
}

Eigen::VectorXd ProjectionNetwork::Predict(CRef from, CRef action) const {
  VFA_THROW_UNLESS(from.size() == state_size_ && action.size() == action_size_,
                   "ProjectionNetwork::Predict(): sizes " << from.size() << " and "
                                                          << action.size() << ", expected "
                                                          << state_size_ << " and "
                                                          << action_size_);
  Eigen::MatrixXd to;
  PredictBatch(from, action, &to);
  return to.col(0);
}

void ProjectionNetwork::PredictBatch(const Eigen::MatrixXd& from, const Eigen::MatrixXd& actions,
                                     Eigen::MatrixXd* to) const {
  VFA_THROW_UNLESS(to != nullptr, "ProjectionNetwork::PredictBatch(): output is null");
  VFA_THROW_UNLESS(from.rows() == state_size_ && actions.rows() == action_size_ &&
                       from.cols() == actions.cols(),
                   "ProjectionNetwork::PredictBatch(): states " << from.rows() << " x "
                                                                << from.cols() << " and actions "
                                                                << actions.rows() << " x "
                                                                << actions.cols()
                                                                << " do not match the model");
  Eigen::MatrixXd inputs(state_size_ + action_size_, from.cols());
  inputs.topRows(state_size_) = from;
  inputs.bottomRows(action_size_) = actions;
  mlp_.EvaluateBatch(inputs, to);
  *to += from;
  if (!action_coupling_.isZero(0.0)) to->noalias() += action_coupling_ * actions;
}

void ProjectionNetwork::PredictMany(CRef from, const Eigen::MatrixXd& actions,
                                    Eigen::MatrixXd* to) const {
  VFA_THROW_UNLESS(from.size() == state_size_, "ProjectionNetwork::PredictMany(): state has size "
                                                   << from.size() << ", expected "
                                                   << state_size_);
  PredictBatch(from.replicate(1, actions.cols()), actions, to);
}

void ProjectionNetwork::PredictWithActionJacobian(CRef from, CRef action, Eigen::VectorXd* to,
                                                  Eigen::MatrixXd* jacobian) const {
  VFA_THROW_UNLESS(to != nullptr && jacobian != nullptr,
                   "ProjectionNetwork::PredictWithActionJacobian(): an output is null");
  VFA_THROW_UNLESS(from.size() == state_size_ && action.size() == action_size_,
                   "ProjectionNetwork::PredictWithActionJacobian(): sizes "
                       << from.size() << " and " << action.size() << ", expected "
                       << state_size_ << " and " << action_size_);
  Eigen::VectorXd input(state_size_ + action_size_);
  input << from, action;
  Eigen::MatrixXd full;
  mlp_.EvaluateWithInputJacobian(input, to, &full);
  *to += from + action_coupling_ * action;
  // d(from + C a + f)/da = C + df/da.
  *jacobian = full.rightCols(action_size_) + action_coupling_;
}

std::string ProjectionNetwork::ToText() const {
  std::ostringstream out;
  const bool coupled = !action_coupling_.isZero(0.0);
  out << kMagic << ' ' << (coupled ? kVersion : 1) << '\n';
  out << "direction " << ToString(direction_) << '\n';
  out << "state_size " << state_size_ << '\n';
  out << "action_size " << action_size_ << '\n';
  out << "time_step " << internal::FormatDouble(time_step_) << '\n';
  out << "action_lower";
  AppendVector(&out, action_bounds_.lower);
  out << "\naction_upper";
  AppendVector(&out, action_bounds_.upper);
  out << "\ndomain_lower";
  AppendVector(&out, domain_.lower);
  out << "\ndomain_upper";
  AppendVector(&out, domain_.upper);
  out << '\n';
  if (coupled) {
    out << "action_coupling";  // column-major, state_size x action_size
    AppendVector(&out, action_coupling_.reshaped());
    out << '\n';
  }
  internal::AppendMlpBody(mlp_, &out);
  return internal::WithChecksum(out.str());
}

ProjectionNetwork ProjectionNetwork::FromText(const std::string& text, const std::string& source) {
  internal::LineReader reader(text, source);
  const long long version = reader.ExpectInt(kMagic);
  if (version != 1 && version != kVersion) {
    reader.Fail("format version " + std::to_string(version) +
                " is not supported (this build reads versions 1 to " + std::to_string(kVersion) + ")");
  }
  Direction direction = Direction::kForward;
  try {
    direction = ProjectionDirectionFromString(reader.Expect("direction", 1)[0]);
  } catch (const std::invalid_argument& e) {
    reader.Fail(e.what());
  }
  const long long s = reader.ExpectInt("state_size");
  const long long a = reader.ExpectInt("action_size");
  if (s < 1 || s > kMaxSize || a < 1 || a > kMaxSize) reader.Fail("sizes are out of range");
  const double time_step = reader.ExpectDoubles("time_step", 1)[0];
  const int si = static_cast<int>(s), ai = static_cast<int>(a);
  // One statement per line: the order of function arguments' evaluation is unspecified.
  Box bounds, domain;
  bounds.lower = ReadVector(&reader, "action_lower", ai);
  bounds.upper = ReadVector(&reader, "action_upper", ai);
  domain.lower = ReadVector(&reader, "domain_lower", si);
  domain.upper = ReadVector(&reader, "domain_upper", si);
  Eigen::MatrixXd coupling;
  if (version >= 2) coupling = ReadVector(&reader, "action_coupling", si * ai).reshaped(si, ai);
  Mlp mlp = internal::ReadMlpBody(&reader);
  if (mlp.input_size() != si + ai || mlp.output_size() != si) {
    reader.Fail("the network's sizes do not match state_size and action_size");
  }
  reader.ExpectChecksumAndEnd();
  try {
    return ProjectionNetwork(direction, time_step, std::move(bounds), std::move(domain),
                             std::move(mlp), std::move(coupling));
  } catch (const std::invalid_argument& e) {
    reader.Fail(e.what());
  }
}

void ProjectionNetwork::Save(const std::string& path) const {
  try {
    WriteFileAtomically(path, ToText());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("ProjectionNetwork::Save(): ") + e.what());
  }
}

ProjectionNetwork ProjectionNetwork::Load(const std::string& path) {
  try {
    return FromText(ReadFile(path), path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("ProjectionNetwork::Load(): ") + e.what());
  }
}

}  // namespace vfa
