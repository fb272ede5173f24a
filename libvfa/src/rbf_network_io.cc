// The saved format of RbfNetwork (docs/model_format.md).

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "text_format.h"
#include "vfa/atomic_file.h"
#include "vfa/rbf_network.h"

namespace vfa {
namespace {

constexpr char kMagic[] = "vfa-rbf-network";
constexpr int kVersion = 1;
// Bounds the allocation a corrupt header could ask for.
constexpr long long kMaxDim = 1 << 16;
constexpr long long kMaxNeurons = 1 << 26;

void AppendVector(std::ostringstream* out, const Eigen::VectorXd& v) {
  for (Eigen::Index k = 0; k < v.size(); ++k) *out << ' ' << internal::FormatDouble(v(k));
}

Eigen::VectorXd ToVector(const std::vector<double>& values, std::size_t begin, std::size_t count) {
  Eigen::VectorXd v(count);
  for (std::size_t k = 0; k < count; ++k) v(k) = values[begin + k];
  return v;
}

}  // namespace

std::string RbfNetwork::ToText() const {
  std::ostringstream out;
  out << kMagic << ' ' << kVersion << '\n';
  out << "shape " << ToString(shape_) << '\n';
  out << "dim " << dim_ << '\n';
  out << "neurons " << num_neurons_ << '\n';
  out << "input_offset";
  AppendVector(&out, input_offset_);
  out << "\ninput_scale";
  AppendVector(&out, input_scale_);
  out << '\n';
  for (int i = 0; i < num_neurons_; ++i) {
    out << "neuron";
    AppendVector(&out, center(i));
    AppendVector(&out, sigma(i));
    out << ' ' << internal::FormatDouble(weights_(i)) << ' '
        << internal::FormatDouble(thresholds_(i)) << '\n';
  }
  return internal::WithChecksum(out.str());
}

RbfNetwork RbfNetwork::FromText(const std::string& text, const std::string& source) {
  internal::LineReader reader(text, source);
  const std::vector<std::string_view> header = reader.Expect(kMagic, -1);
  if (header.size() != 1) reader.Fail("malformed header");
  long long version = 0;
  if (!internal::ParseInt(header[0], &version)) reader.Fail("malformed format version");
  if (version != kVersion) {
    reader.Fail("format version " + std::to_string(version) + " is not supported (this build reads " +
                "version " + std::to_string(kVersion) + ")");
  }
  const std::string shape_name(reader.Expect("shape", 1)[0]);
  if (shape_name != "isotropic" && shape_name != "diagonal") {
    reader.Fail("unknown shape '" + shape_name + "'");
  }
  const Shape shape = RbfShapeFromString(shape_name);
  const long long dim = reader.ExpectInt("dim");
  if (dim < 1 || dim > kMaxDim) reader.Fail("dim " + std::to_string(dim) + " is out of range");
  const long long neurons = reader.ExpectInt("neurons");
  if (neurons < 0 || neurons > kMaxNeurons) {
    reader.Fail("neuron count " + std::to_string(neurons) + " is out of range");
  }
  RbfNetwork network(static_cast<int>(dim), shape);
  const std::vector<double> offset = reader.ExpectDoubles("input_offset", static_cast<int>(dim));
  const std::vector<double> scale = reader.ExpectDoubles("input_scale", static_cast<int>(dim));
  try {
    network.set_input_scaling(ToVector(offset, 0, dim), ToVector(scale, 0, dim));
  } catch (const std::invalid_argument& e) {
    reader.Fail(std::string("invalid input scaling: ") + e.what());
  }
  const int s = network.sigma_size();
  network.Reserve(static_cast<int>(neurons) + 4);
  for (long long i = 0; i < neurons; ++i) {
    const std::vector<double> v = reader.ExpectDoubles("neuron", static_cast<int>(dim + s + 2));
    try {
      network.AddNeuron(ToVector(v, 0, dim), ToVector(v, dim, s), v[dim + s], v[dim + s + 1]);
    } catch (const std::invalid_argument& e) {
      reader.Fail("invalid neuron " + std::to_string(i) + ": " + e.what());
    }
  }
  reader.ExpectChecksumAndEnd();
  return network;
}

void RbfNetwork::Save(const std::string& path) const {
  try {
    WriteFileAtomically(path, ToText());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("RbfNetwork::Save(): ") + e.what());
  }
}

RbfNetwork RbfNetwork::Load(const std::string& path) {
  std::string text;
  try {
    text = ReadFile(path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("RbfNetwork::Load(): ") + e.what());
  }
  try {
    return FromText(text, path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("RbfNetwork::Load(): ") + e.what());
  }
}

}  // namespace vfa
