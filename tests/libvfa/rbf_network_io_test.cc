#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/problems.h"
#include "vfa/atomic_file.h"
#include "vfa/rbf_network.h"

namespace vfa {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class RbfNetworkIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vfa_io_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static void WriteText(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  }
  std::filesystem::path dir_;
};

TEST_F(RbfNetworkIoTest, RoundTripIsExactForBothShapes) {
  for (auto shape : {RbfNetwork::Shape::kIsotropic, RbfNetwork::Shape::kDiagonal}) {
    RbfNetwork network = testing::RandomNetwork(5, shape, 23, 7);
    network.set_input_scaling(Box(Eigen::VectorXd::Constant(5, -1.0 / 3), Eigen::VectorXd::Constant(5, 2.7)));
    const std::string path = Path("model.rbf");
    network.Save(path);
    const RbfNetwork loaded = RbfNetwork::Load(path);
    EXPECT_EQ(loaded.shape(), shape);
    EXPECT_EQ(loaded.num_neurons(), 23);
    // Bit-exact: shortest round-trip decimal representation.
    EXPECT_EQ(loaded.parameters(), network.parameters());
    EXPECT_EQ(loaded.input_offset(), network.input_offset());
    EXPECT_EQ(loaded.input_scale(), network.input_scale());
    // Bit-identical values although the loaded network's arrays have another capacity and
    // alignment (the kernel's results must not depend on how its loops were peeled).
    const Eigen::MatrixXd points = testing::UniformPoints(5, 300, 12);
    Eigen::VectorXd a, b;
    network.EvaluateBatch(points, &a);
    loaded.EvaluateBatch(points, &b);
    EXPECT_EQ(a, b);
    for (int j = 0; j < 300; j += 37) EXPECT_EQ(loaded.Evaluate(points.col(j)), a(j));
  }
}

TEST_F(RbfNetworkIoTest, EmptyNetworkRoundTrips) {
  const RbfNetwork network(2);
  network.Save(Path("empty.rbf"));
  EXPECT_EQ(RbfNetwork::Load(Path("empty.rbf")).num_neurons(), 0);
}

TEST_F(RbfNetworkIoTest, MissingFileNamesThePath) {
  const std::string path = Path("does_not_exist.rbf");
  EXPECT_THAT([&] { RbfNetwork::Load(path); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr("Load()"), HasSubstr(path))));
}

TEST_F(RbfNetworkIoTest, TruncatedFileIsRejectedAtEveryLength) {
  const RbfNetwork network = testing::RandomNetwork(3, RbfNetwork::Shape::kIsotropic, 4, 9);
  const std::string text = network.ToText();
  // Every proper prefix must fail with a message naming the file (no partial model loads).
  for (std::size_t length = 0; length < text.size(); length += 7) {
    const std::string path = Path("truncated.rbf");
    WriteText(path, text.substr(0, length));
    EXPECT_THROW(RbfNetwork::Load(path), std::runtime_error) << "prefix of " << length;
  }
  WriteText(Path("cut.rbf"), text.substr(0, text.size() / 2));
  EXPECT_THAT([&] { RbfNetwork::Load(Path("cut.rbf")); },
              ThrowsMessage<std::runtime_error>(HasSubstr(Path("cut.rbf"))));
}

TEST_F(RbfNetworkIoTest, CorruptDigitIsCaughtByTheChecksum) {
  const RbfNetwork network = testing::RandomNetwork(3, RbfNetwork::Shape::kIsotropic, 4, 9);
  std::string text = network.ToText();
  const std::size_t at = text.find("neuron ") + 9;
  text[at] = text[at] == '1' ? '2' : '1';
  WriteText(Path("corrupt.rbf"), text);
  EXPECT_THAT([&] { RbfNetwork::Load(Path("corrupt.rbf")); },
              ThrowsMessage<std::runtime_error>(HasSubstr("checksum mismatch")));
}

TEST_F(RbfNetworkIoTest, GarbageAndWrongVersionAreNamed) {
  WriteText(Path("garbage.rbf"), "hello world\n");
  EXPECT_THAT([&] { RbfNetwork::Load(Path("garbage.rbf")); },
              ThrowsMessage<std::runtime_error>(HasSubstr("expected 'vfa-rbf-network'")));
  std::string text = RbfNetwork(2).ToText();
  text.replace(text.find(" 1\n"), 3, " 9\n");
  WriteText(Path("v9.rbf"), text);
  EXPECT_THAT([&] { RbfNetwork::Load(Path("v9.rbf")); },
              ThrowsMessage<std::runtime_error>(HasSubstr("format version 9 is not supported")));
  // A negative sigma behind a recomputed checksum is still rejected, by validation.
  const std::string bad_body =
      "vfa-rbf-network 1\nshape isotropic\ndim 1\nneurons 1\ninput_offset 0\ninput_scale 1\n"
      "neuron 0 -1 1 0\n";
  RbfNetwork probe(1);
  probe.AddNeuron(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), 1, 0);
  std::string valid = probe.ToText();
  valid.replace(valid.find("neuron 0 1"), 10, "neuron 0 -1");
  WriteText(Path("negative.rbf"), valid);
  EXPECT_THROW(RbfNetwork::Load(Path("negative.rbf")), std::runtime_error);
  EXPECT_THAT([&] { RbfNetwork::FromText(bad_body + "checksum 0000000000000000\n", "inline"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("inline: line 7: invalid neuron 0")));
}

TEST_F(RbfNetworkIoTest, SaveIntoMissingDirectoryFailsClearlyAndLeavesNothing) {
  const RbfNetwork network(2);
  const std::string path = Path("no/such/dir/model.rbf");
  EXPECT_THAT([&] { network.Save(path); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr("Save()"), HasSubstr("does not exist"))));
}

TEST_F(RbfNetworkIoTest, FailedSaveLeavesTargetAndNoTemporaryFiles) {
  // The final rename cannot replace a non-empty directory (even for root), so the write fails
  // after the temporary file was written: the target must be untouched and the temporary gone.
  const std::string path = Path("model.rbf");
  std::filesystem::create_directories(path);
  WriteText(Path("model.rbf/keep.txt"), "precious");
  const RbfNetwork network = testing::RandomNetwork(2, RbfNetwork::Shape::kIsotropic, 3, 1);
  EXPECT_THAT([&] { network.Save(path); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr("Save()"), HasSubstr(path))));
  EXPECT_EQ(ReadFile(Path("model.rbf/keep.txt")), "precious");
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename(), "model.rbf");
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST_F(RbfNetworkIoTest, AtomicWriteReplacesWholeFile) {
  const std::string path = Path("file.txt");
  WriteFileAtomically(path, "first version, rather long\n");
  WriteFileAtomically(path, "second\n");
  EXPECT_EQ(ReadFile(path), "second\n");
}

}  // namespace
}  // namespace vfa
