// The tests' one way to the reference data in tests/data/ (README.md there names each source).
// Every function throws TestDataError, whose message is one line naming the file and the
// reason, when a file is missing or does not parse: GoogleTest reports it as the test's failure,
// so a test never crashes on bad data and never passes on none.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wheelwear::testing {

class TestDataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The error for `relative` (a path under tests/data) and `reason`, for a test's own parser.
TestDataError DataError(std::string_view relative, std::string_view reason);

// The absolute path of `relative` (e.g. "en15302/delta_r_E1.txt") under tests/data; throws if
// there is no such regular file.
std::string DataFile(std::string_view relative);

// The whole text of the file.
std::string ReadDataText(std::string_view relative);

// A table of whitespace-separated numbers with `columns` numbers a row: out[c] is column c.
// Throws on a token that is not a number, on a last row cut short, and on an empty file.
std::vector<std::vector<double>> ReadDataColumns(std::string_view relative, size_t columns);

}  // namespace wheelwear::testing
