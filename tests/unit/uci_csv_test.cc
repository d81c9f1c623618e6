#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/recognition/uci_csv.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

std::string Row(int agents, double value, const std::string& label) {
  std::string row;
  for (int k = 0; k < agents * kRawFeatureCount; ++k) row += std::to_string(value + k) + ",";
  return row + label + "\n";
}

Result<LabelledDataset> Read(const std::string& text, int agents) {
  std::istringstream in(text);
  return ReadUciCsv(in, agents);
}

TEST(UciCsv, RoundTripsAGeneratedDataSet) {
  LabelledDataset data;
  data.agents = 3;
  data.ticks_per_window = 2;
  for (int w = 0; w < 4; ++w) {
    data.windows.push_back({-1, 0, static_cast<uint8_t>(w % 2), {}});
    for (int k = 0; k < data.rows_per_window() * kRawFeatureCount; ++k) {
      data.features.push_back(0.1f * static_cast<float>(k) - static_cast<float>(w) * 7.25f);
    }
  }
  std::stringstream csv;
  ASSERT_TRUE(WriteUciCsv(data, csv).ok());
  EXPECT_THAT(csv.str().substr(0, 40), HasSubstr("x1,y1,xVel1,yVel1,xA1,yA1,xS1,yS1,xC1"));
  Result<LabelledDataset> back = ReadUciCsv(csv, 3);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->ticks_per_window, 1);  // one snapshot per CSV row
  ASSERT_EQ(back->windows.size(), 8u);
  EXPECT_EQ(back->features, data.features);  // floats are written exactly
  for (size_t r = 0; r < 8; ++r) EXPECT_EQ(back->windows[r].label, data.windows[r / 2].label);
}

TEST(UciCsv, AcceptsHeaderlessRowsAndBlankLines) {
  Result<LabelledDataset> data = Read(Row(2, 1.5, "1") + "\n" + Row(2, -3, "0.0"), 2);
  ASSERT_TRUE(data.ok()) << data.status().message();
  EXPECT_EQ(data->windows.size(), 2u);
  EXPECT_EQ(data->windows[0].label, 1);
  EXPECT_EQ(data->windows[1].label, 0);
  EXPECT_FLOAT_EQ(data->features[1], 2.5f);
}

TEST(UciCsv, RejectsAWrongColumnCountNamingLineAndColumn) {
  std::string short_row;  // 23 features and a label: one feature missing
  for (int k = 0; k < 23; ++k) short_row += "1.0,";
  Result<LabelledDataset> r = Read(Row(2, 0, "1") + short_row + "1\n", 2);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("line 2"));
  EXPECT_THAT(r.status().message(), HasSubstr("expected 25 columns"));
  r = Read(Row(2, 0, "1,7"), 2);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("line 1, column 26: too many columns"));
}

TEST(UciCsv, RejectsNonNumericAndNonFiniteValues) {
  std::string row = Row(1, 0, "1");
  Result<LabelledDataset> r = Read(row + "0,1,2,abc,4,5,6,7,8,9,10,11,1\n", 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "line 2, column 4: 'abc' is not a number");
  r = Read("0,1,2,3,nan,5,6,7,8,9,10,11,1\n", 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "line 1, column 5: value is not finite");
  r = Read("0,1,2,3,4,5,6,7,8,9,10,inf,0\n", 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "line 1, column 12: value is not finite");
}

TEST(UciCsv, RejectsBadLabels) {
  Result<LabelledDataset> r = Read(Row(1, 0, "2"), 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "line 1, column 13: class must be 0 or 1, got '2'");
  r = Read(Row(1, 0, "yes"), 1);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("column 13: 'yes' is not a number"));
}

TEST(UciCsv, RejectsEmptyInput) {
  Result<LabelledDataset> r = Read("", 200);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "the CSV holds no data rows");
  std::string header;
  for (int k = 0; k < 13; ++k) header += (k ? ",h" : "h") + std::to_string(k);
  r = Read(header + "\n", 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "the CSV holds no data rows");
}

}  // namespace
}  // namespace comot
