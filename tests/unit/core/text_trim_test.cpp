// Fields of a line: trimmed, split at every comma (empty fields kept) or at runs of
// separators (none empty).

#include "semex/core/text_trim.hpp"

#include <gtest/gtest.h>

#include <string_view>
#include <vector>

namespace semex {
namespace {

using Fields = std::vector<std::string_view>;

TEST(TextTrim, TrimsAsciiWhitespaceOnly) {
  EXPECT_EQ(trim_whitespace(" \t a b \r\n"), "a b");
  EXPECT_EQ(trim_whitespace("   "), "");
  EXPECT_EQ(trim_whitespace("x"), "x");
}

TEST(TextTrim, SplitAtCommasKeepsEmptyFieldsAndTrimsEach) {
  EXPECT_EQ(split_at_commas("a, b ,c"), (Fields{"a", "b", "c"}));
  EXPECT_EQ(split_at_commas(",a,,b"), (Fields{"", "a", "", "b"}));
  EXPECT_EQ(split_at_commas("a,"), (Fields{"a", ""}));
  EXPECT_EQ(split_at_commas(""), (Fields{""}));
  EXPECT_EQ(split_at_commas("  one  "), (Fields{"one"}));
}

TEST(TextTrim, SplitAtRunsDropsEmptyFields) {
  const auto space = [](char c) { return c == ' '; };
  EXPECT_EQ(split_at_runs(" a  b ", space), (Fields{"a", "b"}));
  EXPECT_EQ(split_at_runs("", space), Fields{});
  EXPECT_EQ(split_at_runs("   ", space), Fields{});
  EXPECT_EQ(split_at_runs("1.5\t2,3", [](char c) { return c == '\t' || c == ','; }),
            (Fields{"1.5", "2", "3"}));
  EXPECT_EQ(split_at_runs("x \t y", is_ascii_space), (Fields{"x", "y"}));
}

}  // namespace
}  // namespace semex
