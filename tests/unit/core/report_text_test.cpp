// The small helpers the reports share: fixed-decimal numbers with a text for "undefined",
// null for a JSON number that is undefined, and image sizes in messages.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "semex/core/json_number.hpp"
#include "semex/core/number_text.hpp"
#include "semex/core/size_text.hpp"

namespace semex {
namespace {

constexpr double kNotANumber = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

TEST(FormatFixed, RoundsToTheDecimalsAsked) {
  EXPECT_EQ(format_fixed(12.345678, 2, "-"), "12.35");
  EXPECT_EQ(format_fixed(12.5, 0, "-"), "12");  // ties to even, as printf
  EXPECT_EQ(format_fixed(3.0, 3, "-"), "3.000");
  EXPECT_EQ(format_fixed(-0.25, 1, "-"), "-0.2");
  EXPECT_EQ(format_fixed(1.0, -4, "-"), "1");            // clamped to 0 decimals
  EXPECT_EQ(format_fixed(1.0, 12, "-"), "1.000000000");  // clamped to 9
}

TEST(FormatFixed, AnUndefinedValueIsTheCallersText) {
  EXPECT_EQ(format_fixed(kNotANumber, 2, "n/a"), "n/a");
  EXPECT_EQ(format_fixed(kInfinity, 2, "-"), "-");
  EXPECT_EQ(format_fixed(-kInfinity, 1, "-"), "-");
}

TEST(NumberOrNull, FiniteNumbersStayNumbers) {
  const nlohmann::json j = number_or_null<nlohmann::json>(2.5);
  ASSERT_TRUE(j.is_number());
  EXPECT_DOUBLE_EQ(j.get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(number_or_null<nlohmann::json>(std::optional<double>(0.0)).get<double>(), 0.0);
}

TEST(NumberOrNull, NanInfinityAndNoValueAreNull) {
  EXPECT_TRUE(number_or_null<nlohmann::json>(kNotANumber).is_null());
  EXPECT_TRUE(number_or_null<nlohmann::json>(kInfinity).is_null());
  EXPECT_TRUE(number_or_null<nlohmann::json>(-kInfinity).is_null());
  EXPECT_TRUE(number_or_null<nlohmann::json>(std::optional<double>()).is_null());
  EXPECT_TRUE(number_or_null<nlohmann::json>(std::optional<double>(kNotANumber)).is_null());
}

TEST(SizeText, WidthByHeight) {
  EXPECT_EQ(size_text(cv::Size(640, 480)), "640x480");
  EXPECT_EQ(size_text(cv::Size(0, 0)), "0x0");
}

}  // namespace
}  // namespace semex
