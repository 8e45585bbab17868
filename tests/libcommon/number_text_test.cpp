// libcommon/number_text.hpp: by default the shortest text that reads back to the same double; with
// a digit count, printf's %.Ng (the messages that round coordinates to 9 or 17 digits).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "libcommon/number_text.hpp"

using namespace offsetmesh;

TEST(NumberText, ShortestTextReadsBackToTheSameDouble) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-300, 12345678.9, 1e21}) {
    const std::string text = number_text(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(2.0), "2");
  EXPECT_EQ(point_text({0.5, -3.0}), "(0.5, -3)");
}

TEST(NumberText, SignificantDigitsAsPrintfG) {
  EXPECT_EQ(number_text(1.0 / 3.0, 3), "0.333");
  EXPECT_EQ(number_text(123456.0, 3), "1.23e+05");
  EXPECT_EQ(number_text(1.0 / 3.0, 9), "0.333333333");
  EXPECT_EQ(number_text(0.1, 17), "0.10000000000000001");
  EXPECT_EQ(point_text({1.0 / 3.0, 2.0}, 9), "(0.333333333, 2)");
  EXPECT_EQ(point_text({0.1, -1e-30}, 17), "(0.10000000000000001, -1.0000000000000001e-30)");
}
