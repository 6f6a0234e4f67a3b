#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"

#include <gtest/gtest.h>

TEST(Error, InputMessageIsOneLineWithFileAndPlace) {
  const auto m = sphworks::input_message("case.toml", "line 4", "bad\nvalue", "use a number");
  EXPECT_EQ(m, "case.toml:line 4: bad value; use a number");
  EXPECT_EQ(sphworks::input_message("", "", "oops"), "oops");
}

TEST(Log, FormatDuration) {
  EXPECT_EQ(sphworks::format_duration(3.25), "3.2 s");
  EXPECT_EQ(sphworks::format_duration(75), "1 min 15 s");
  EXPECT_EQ(sphworks::format_duration(7500), "2 h 05 min");
  EXPECT_EQ(sphworks::format_duration(-1), "?");
}
