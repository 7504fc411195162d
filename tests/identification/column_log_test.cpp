// The shared named-column log reader and writer (column_log.hpp) and the channel fit's figures
// (channel_fit.hpp), on a format of their own: the motor and PTU log tests cover the two kinds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "identification/channel_fit.hpp"
#include "identification/column_log.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::identification {
namespace {

using ::testing::HasSubstr;

const ColumnLogFormat kFormat{{"t", "x", "y"}, {"t", "x"}, 3, {}};

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto path = test_support::scratch_root() / name;
  std::ofstream(path) << text;
  return path;
}

TEST(ColumnLog, ReadsKnownColumnsInTheFormatsOrderAndLeavesAnAbsentOneEmpty) {
  const ColumnLog log = read_column_log(write("xy.csv", "x,t\n# comment\n1,0\n\n2,0.5\n3,1\n"), kFormat);
  EXPECT_EQ(log.column("t"), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(log.column("x"), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_FALSE(log.has("y"));
  EXPECT_TRUE(log.has("x"));
  EXPECT_THROW((void)log.column("z"), std::logic_error);
}

TEST(ColumnLog, NamesTheFileLineAndColumn) {
  auto error = [](const std::string& name, const std::string& text) {
    try {
      (void)read_column_log(write(name, text), kFormat);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("unknown.csv", "t,x,z\n"), HasSubstr("unknown.csv: line 1: column z: unknown column (known: t, x, y)"));
  EXPECT_THAT(error("missing.csv", "\nt,y\n"), HasSubstr("missing.csv: line 2: column x: is missing (header has: t, y)"));
  EXPECT_THAT(error("nan.csv", "t,x\n0,1\n1,nan\n"), HasSubstr("nan.csv: line 3: column x: must be a number, got 'nan'"));
  EXPECT_THAT(error("back.csv", "t,x\n0,1\n1,1\n0.5,1\n"), HasSubstr("back.csv: line 4: column t: 0.5 does not increase"));
  EXPECT_THAT(error("few.csv", "t,x\n0,1\n1,1\n"), HasSubstr("few.csv: has 2 data rows, at least 3 are needed"));
}

TEST(ColumnLog, TheCheckInMemoryRequiresEveryRequiredColumnAndAcceptsAnAbsentOptionalOne) {
  const std::vector<double> t{0, 1, 2}, x{1, 2, 3}, none;
  EXPECT_NO_THROW(check_log_columns("mem", t, {{"x", &x}, {"y", &none, true}}, 3));
  EXPECT_THROW(check_log_columns("mem", t, {{"x", &none}}, 3), std::invalid_argument);
  const std::vector<double> bad{1, NAN, 3};
  try {
    check_log_columns("mem", t, {{"x", &bad}}, 3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("mem: sample 1 is not finite"));
  }
  EXPECT_EQ(column_log_csv(t, {{"x", &x}, {"y", &none, true}}), "t,x\n0,1\n1,2\n2,3\n");
}

TEST(ChannelFit, ResidualFiguresMatchAHandCalculation) {
  // y = (1, 2, 3), yhat = (1, 2, 5): rms = sqrt(4 / 3); spread sqrt(2 / 3); nrmse = sqrt(2).
  const ChannelFit f = make_channel_fit("angle", "rad", {1, 2, 3}, {1, 2, 5}, 0.1, false);
  EXPECT_DOUBLE_EQ(f.rms_residual, std::sqrt(4.0 / 3.0));
  EXPECT_DOUBLE_EQ(f.nrmse, std::sqrt(2.0));
  EXPECT_TRUE(std::isnan(make_channel_fit("flat", "rad", {1, 1}, {1, 2}, 0.1, true).nrmse));
  EXPECT_THROW((void)make_channel_fit("short", "rad", {1, 2}, {1}, 0.1, true), std::invalid_argument);
}

}  // namespace
}  // namespace saccade::identification
