// The saved format of Mlp (docs/learned_projections.md, "File formats").

#include <stdexcept>
#include <string>

#include "mlp_text.h"
#include "vfa/atomic_file.h"

namespace vfa {
namespace internal {
namespace {

// Bound the allocation a corrupt header could ask for.
constexpr long long kMaxLayers = 64;
constexpr long long kMaxLayerSize = 1 << 16;
constexpr long long kMaxParameters = 1LL << 28;

void AppendVector(std::ostringstream* out, const Eigen::VectorXd& v) {
  for (Eigen::Index k = 0; k < v.size(); ++k) *out << ' ' << FormatDouble(v(k));
}

Eigen::VectorXd ReadVector(LineReader* reader, const char* key, int size) {
  const std::vector<double> values = reader->ExpectDoubles(key, size);
  return Eigen::Map<const Eigen::VectorXd>(values.data(), size);
}

}  // namespace

void AppendMlpBody(const Mlp& mlp, std::ostringstream* out) {
  const std::vector<int>& sizes = mlp.options().layer_sizes;
  *out << "layers " << sizes.size();
  for (int size : sizes) *out << ' ' << size;
  *out << "\nhidden_activation " << ToString(mlp.options().hidden_activation) << '\n';
  *out << "output_activation " << ToString(mlp.options().output_activation) << '\n';
  *out << "input_offset";
  AppendVector(out, mlp.input_offset());
  *out << "\ninput_scale";
  AppendVector(out, mlp.input_scale());
  *out << "\noutput_offset";
  AppendVector(out, mlp.output_offset());
  *out << "\noutput_scale";
  AppendVector(out, mlp.output_scale());
  *out << '\n';
  const Eigen::VectorXd theta = mlp.parameters();
  Eigen::Index k = 0;
  for (std::size_t l = 1; l < sizes.size(); ++l) {
    const Eigen::Index count = static_cast<Eigen::Index>(sizes[l]) * (sizes[l - 1] + 1);
    *out << "layer";
    AppendVector(out, theta.segment(k, count));
    *out << '\n';
    k += count;
  }
}

Mlp ReadMlpBody(LineReader* reader) {
  const std::vector<std::string_view> words = reader->Expect("layers", -1);
  long long count = 0;
  if (words.empty() || !ParseInt(words[0], &count) || count < 2 || count > kMaxLayers ||
      static_cast<long long>(words.size()) != count + 1) {
    reader->Fail("malformed 'layers' line (expected a count >= 2, then that many sizes)");
  }
  Mlp::Options options;
  options.layer_sizes.clear();
  long long parameters = 0;
  for (long long l = 1; l <= count; ++l) {
    long long size = 0;
    if (!ParseInt(words[l], &size) || size < 1 || size > kMaxLayerSize) {
      reader->Fail("layer size '" + std::string(words[l]) + "' is out of range");
    }
    if (l > 1) parameters += size * (options.layer_sizes.back() + 1);
    options.layer_sizes.push_back(static_cast<int>(size));
  }
  if (parameters > kMaxParameters) reader->Fail("the network has too many parameters");
  try {
    options.hidden_activation =
        ActivationFromString(reader->Expect("hidden_activation", 1)[0]);
    options.output_activation =
        ActivationFromString(reader->Expect("output_activation", 1)[0]);
  } catch (const std::invalid_argument& e) {
    reader->Fail(e.what());
  }
  Mlp mlp(options);
  const int in = mlp.input_size(), out = mlp.output_size();
  const Eigen::VectorXd input_offset = ReadVector(reader, "input_offset", in);
  const Eigen::VectorXd input_scale = ReadVector(reader, "input_scale", in);
  const Eigen::VectorXd output_offset = ReadVector(reader, "output_offset", out);
  const Eigen::VectorXd output_scale = ReadVector(reader, "output_scale", out);
  Eigen::VectorXd theta(mlp.num_parameters());
  Eigen::Index k = 0;
  for (std::size_t l = 1; l < options.layer_sizes.size(); ++l) {
    const int layer_count = options.layer_sizes[l] * (options.layer_sizes[l - 1] + 1);
    theta.segment(k, layer_count) = ReadVector(reader, "layer", layer_count);
    k += layer_count;
  }
  try {
    mlp.set_input_normalization(input_offset, input_scale);
    mlp.set_output_normalization(output_offset, output_scale);
    mlp.set_parameters(theta);
  } catch (const std::invalid_argument& e) {
    reader->Fail(e.what());
  }
  return mlp;
}

}  // namespace internal

namespace {
constexpr char kMagic[] = "vfa-mlp";
constexpr int kVersion = 1;
}  // namespace

std::string Mlp::ToText() const {
  std::ostringstream out;
  out << kMagic << ' ' << kVersion << '\n';
  internal::AppendMlpBody(*this, &out);
  return internal::WithChecksum(out.str());
}

Mlp Mlp::FromText(const std::string& text, const std::string& source) {
  internal::LineReader reader(text, source);
  const long long version = reader.ExpectInt(kMagic);
  if (version != kVersion) {
    reader.Fail("format version " + std::to_string(version) +
                " is not supported (this build reads version " + std::to_string(kVersion) + ")");
  }
  Mlp mlp = internal::ReadMlpBody(&reader);
  reader.ExpectChecksumAndEnd();
  return mlp;
}

void Mlp::Save(const std::string& path) const {
  try {
    WriteFileAtomically(path, ToText());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("Mlp::Save(): ") + e.what());
  }
}

Mlp Mlp::Load(const std::string& path) {
  try {
    return FromText(ReadFile(path), path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("Mlp::Load(): ") + e.what());
  }
}

}  // namespace vfa
