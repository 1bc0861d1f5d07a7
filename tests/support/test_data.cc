#include "tests/support/test_data.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace wheelwear::testing {
namespace {

[[noreturn]] void Fail(std::string_view relative, std::string_view reason) {
  throw DataError(relative, reason);
}

}  // namespace

TestDataError DataError(std::string_view relative, std::string_view reason) {
  return TestDataError("test data tests/data/" + std::string(relative) + ": " +
                       std::string(reason));
}

std::string DataFile(std::string_view relative) {
  const std::filesystem::path path = std::filesystem::path(WHEELWEAR_TEST_DATA_DIR) / relative;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    Fail(relative, ec ? ec.message() : "not a regular file");
  }
  return path.string();
}

std::string ReadDataText(std::string_view relative) {
  std::ifstream in(DataFile(relative), std::ios::binary);
  if (!in) Fail(relative, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) Fail(relative, "read error");
  return text.str();
}

std::vector<std::vector<double>> ReadDataColumns(std::string_view relative, size_t columns) {
  if (columns == 0) Fail(relative, "asked for 0 columns");
  const std::string text = ReadDataText(relative);
  std::vector<std::vector<double>> out(columns);
  size_t count = 0, line = 1;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    if (*p == '\n') ++line;
    if (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
      ++p;
      continue;
    }
    double v = 0;
    const auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || (next < end && !std::isspace(static_cast<unsigned char>(*next)))) {
      const char* token_end = p;
      while (token_end < end && !std::isspace(static_cast<unsigned char>(*token_end))) ++token_end;
      Fail(relative, "line " + std::to_string(line) + ": '" + std::string(p, token_end) +
                         "' is not a number");
    }
    out[count % columns].push_back(v);
    ++count;
    p = next;
  }
  if (count == 0) Fail(relative, "no numbers in the file");
  if (count % columns != 0) {
    Fail(relative,
         std::to_string(count) + " numbers do not make rows of " + std::to_string(columns));
  }
  return out;
}

}  // namespace wheelwear::testing
