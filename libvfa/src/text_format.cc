#include "text_format.h"

#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace vfa::internal {

std::uint64_t Fnv1a64(std::string_view data) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : data) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string FormatDouble(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

bool ParseDouble(std::string_view token, double* value) {
  const auto result = std::from_chars(token.data(), token.data() + token.size(), *value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size();
}

bool ParseInt(std::string_view token, long long* value) {
  const auto result = std::from_chars(token.data(), token.data() + token.size(), *value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size();
}

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

std::string WithChecksum(const std::string& body) {
  char hex[32];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(Fnv1a64(body)));
  return body + "checksum " + hex + "\n";
}

LineReader::LineReader(std::string_view text, std::string source)
    : text_(text), source_(std::move(source)) {}

void LineReader::Fail(const std::string& problem) const {
  throw std::runtime_error(source_ + ": line " + std::to_string(line_number_) + ": " + problem);
}

std::vector<std::string_view> LineReader::Expect(std::string_view key, int count) {
  if (pos_ >= text_.size()) {
    ++line_number_;
    Fail("file is truncated: expected '" + std::string(key) + "'");
  }
  std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) {
    ++line_number_;
    Fail("file is truncated: line '" + std::string(key) + "' has no end");
  }
  std::string_view line = text_.substr(pos_, end - pos_);
  pos_ = end + 1;
  ++line_number_;
  std::vector<std::string_view> words = SplitWords(line);
  if (words.empty() || words[0] != key) {
    Fail("expected '" + std::string(key) + "', found '" + std::string(line.substr(0, 40)) + "'");
  }
  words.erase(words.begin());
  if (count >= 0 && static_cast<int>(words.size()) != count) {
    Fail("'" + std::string(key) + "' has " + std::to_string(words.size()) + " values, expected " +
         std::to_string(count));
  }
  return words;
}

std::vector<double> LineReader::ExpectDoubles(std::string_view key, int count) {
  std::vector<double> values;
  for (std::string_view word : Expect(key, count)) {
    double v;
    if (!ParseDouble(word, &v)) Fail("'" + std::string(word) + "' is not a number");
    values.push_back(v);
  }
  return values;
}

long long LineReader::ExpectInt(std::string_view key) {
  std::string_view word = Expect(key, 1)[0];
  long long v;
  if (!ParseInt(word, &v)) Fail("'" + std::string(word) + "' is not an integer");
  return v;
}

void LineReader::ExpectChecksumAndEnd() {
  const std::size_t body_end = pos_;
  std::string_view hex = Expect("checksum", 1)[0];
  char expected[32];
  std::snprintf(expected, sizeof(expected), "%016llx",
                static_cast<unsigned long long>(Fnv1a64(text_.substr(0, body_end))));
  if (hex != expected) Fail("checksum mismatch: the file is corrupt");
  if (pos_ != text_.size()) Fail("unexpected data after the checksum");
}

}  // namespace vfa::internal
