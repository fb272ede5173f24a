#pragma once

// Helpers shared by vfa's versioned text model formats (private to libvfa).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vfa::internal {

/// FNV-1a 64-bit hash; detects accidental corruption of saved models (not an integrity MAC).
std::uint64_t Fnv1a64(std::string_view data);

/// Shortest decimal text that reads back as exactly `value` (std::to_chars).
std::string FormatDouble(double value);

/// Reads a whole-token double with std::from_chars. Returns false on junk or trailing text.
bool ParseDouble(std::string_view token, double* value);
bool ParseInt(std::string_view token, long long* value);

/// Splits on blanks.
std::vector<std::string_view> SplitWords(std::string_view line);

/// Appends "checksum <hex>\n" over `body` and returns the whole text.
std::string WithChecksum(const std::string& body);

/// A line-oriented reader over a model text that throws std::runtime_error messages of the form
/// "<source>: line N: <problem>".
class LineReader {
 public:
  LineReader(std::string_view text, std::string source);
  /// The words of the next line, which must start with `key` and have `count` values after it
  /// (any count if count < 0). Returns the values.
  std::vector<std::string_view> Expect(std::string_view key, int count);
  std::vector<double> ExpectDoubles(std::string_view key, int count);
  long long ExpectInt(std::string_view key);
  /// Verifies that the next line is the checksum of everything before it and that nothing
  /// follows.
  void ExpectChecksumAndEnd();
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0;
  int line_number_ = 0;
};

}  // namespace vfa::internal
