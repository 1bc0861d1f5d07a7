// The test-data helper: the reference data of tests/data is there and readable, and a file that
// is missing or does not parse gives one line naming the file and the reason, not a crash.
#include "tests/support/test_data.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace wheelwear::testing {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

const auto kOneLine = Not(HasSubstr("\n"));

TEST(TestData, AMissingFileFailsNamingTheFile) {
  EXPECT_THAT([] { DataFile("en15302/no_such_case.txt"); },
              ThrowsMessage<TestDataError>(AllOf(HasSubstr("tests/data/en15302/no_such_case.txt"),
                                                 HasSubstr("No such file"), kOneLine)));
  EXPECT_THAT([] { ReadDataColumns("no_such_folder/x.txt", 1); },
              ThrowsMessage<TestDataError>(HasSubstr("tests/data/no_such_folder/x.txt")));
  EXPECT_THAT([] { ReadDataText("en15302"); },
              ThrowsMessage<TestDataError>(HasSubstr("en15302: not a regular file")));
}

TEST(TestData, TextThatIsNotATableFailsNamingTheLine) {
  // README.md is prose: its first token, '#', is not a number.
  EXPECT_THAT(
      [] { ReadDataColumns("en15302/README.md", 2); },
      ThrowsMessage<TestDataError>(AllOf(HasSubstr("tests/data/en15302/README.md"),
                                         HasSubstr("line 1: '#' is not a number"), kOneLine)));
}

TEST(TestData, ARowCutShortFails) {
  // delta_r_E1.txt holds 137 values (y = -6.8..6.8 mm in 0.1 mm): not rows of two.
  EXPECT_THAT([] { ReadDataColumns("en15302/delta_r_E1.txt", 2); },
              ThrowsMessage<TestDataError>(HasSubstr("137 numbers do not make rows of 2")));
  const auto one = ReadDataColumns("en15302/delta_r_E1.txt", 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].size(), 137u);
}

TEST(TestData, ColumnsAreReadInOrder) {
  // reference_E1.txt, first row: amplitude 1.000 mm, tan(gamma_e) 0.125, band 0.175 / 0.075.
  const auto table = ReadDataColumns("en15302/reference_E1.txt", 6);
  ASSERT_EQ(table.size(), 6u);
  ASSERT_FALSE(table[0].empty());
  EXPECT_DOUBLE_EQ(table[0][0], 1.0);
  EXPECT_DOUBLE_EQ(table[1][0], 0.125);
  EXPECT_DOUBLE_EQ(table[2][0], 0.175);
  EXPECT_DOUBLE_EQ(table[3][0], 0.075);
  for (const auto& column : table) EXPECT_EQ(column.size(), table[0].size());
}

}  // namespace
}  // namespace wheelwear::testing
