#include "storage/frames_codec.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace comot {
namespace {

using ::testing::HasSubstr;

SwarmFrame Frame(std::vector<double> x, std::vector<double> y, std::vector<double> vx, std::vector<double> vy) {
  SwarmFrame frame;
  frame.x = std::move(x);
  frame.y = std::move(y);
  frame.vx = std::move(vx);
  frame.vy = std::move(vy);
  return frame;
}

TEST(FramesCodec, RoundTripIsExactForFloatRepresentableValues) {
  // Values chosen to exercise sign, tiny and large magnitudes and a non-dyadic float32 value.
  const double odd = static_cast<double>(0.1f);
  const std::vector<SwarmFrame> frames = {
      Frame({1.5, -0.25}, {odd, 1e-30}, {3.0e30, -7.0}, {0.0, -0.0}),
      Frame({12345.6787109375, std::numeric_limits<float>::denorm_min()}, {-1.0, 2.0},
            {static_cast<double>(std::numeric_limits<float>::max()), 0.5}, {-0.125, 64.0}),
  };
  const std::vector<double> seconds = {0.1, 1.7e9 + 0.123};
  Result<std::vector<std::uint8_t>> blob = EncodeFrames(frames, seconds);
  ASSERT_TRUE(blob.ok()) << blob.status().message();
  ASSERT_EQ(blob->size(), 2 * 2 * kBytesPerRobotFrame + 2 * kBytesPerFrameSeconds);

  Result<DecodedFrames> decoded = DecodeFrames(*blob, 2, 2);
  ASSERT_TRUE(decoded.ok()) << decoded.status().message();
  ASSERT_EQ(decoded->frames.size(), 2u);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (std::size_t r = 0; r < 2; ++r) {
      EXPECT_EQ(decoded->frames[f].x[r], static_cast<double>(static_cast<float>(frames[f].x[r])));
      EXPECT_EQ(decoded->frames[f].y[r], static_cast<double>(static_cast<float>(frames[f].y[r])));
      EXPECT_EQ(decoded->frames[f].vx[r], static_cast<double>(static_cast<float>(frames[f].vx[r])));
      EXPECT_EQ(decoded->frames[f].vy[r], static_cast<double>(static_cast<float>(frames[f].vy[r])));
    }
  }
  EXPECT_EQ(decoded->frames[0].x[0], 1.5);
  EXPECT_EQ(decoded->frames[0].y[0], odd);
  EXPECT_EQ(decoded->frames[1].x[0], 12345.6787109375);
  EXPECT_TRUE(std::signbit(decoded->frames[0].vy[1]));
  EXPECT_EQ(decoded->seconds, seconds);  // float64: exact
}

TEST(FramesCodec, LayoutIsLittleEndianFloat32PerRobotThenSeconds) {
  Result<std::vector<std::uint8_t>> blob = EncodeFrames({Frame({1.0}, {-2.0}, {0.5}, {0.0})}, std::vector{1.0});
  ASSERT_TRUE(blob.ok());
  const std::vector<std::uint8_t> expected = {
      0x00, 0x00, 0x80, 0x3F,  // 1.0f
      0x00, 0x00, 0x00, 0xC0,  // -2.0f
      0x00, 0x00, 0x00, 0x3F,  // 0.5f
      0x00, 0x00, 0x00, 0x00,  // 0.0f
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // 1.0 (float64)
  };
  EXPECT_EQ(*blob, expected);
}

TEST(FramesCodec, SecondsAreOptional) {
  Result<std::vector<std::uint8_t>> blob = EncodeFrames({Frame({1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3})});
  ASSERT_TRUE(blob.ok());
  EXPECT_EQ(blob->size(), 3 * kBytesPerRobotFrame);
  Result<DecodedFrames> decoded = DecodeFrames(*blob, 3, 1);
  ASSERT_TRUE(decoded.ok());
  EXPECT_TRUE(decoded->seconds.empty());
  EXPECT_EQ(decoded->frames[0].x, (std::vector<double>{1, 2, 3}));
}

TEST(FramesCodec, EncodeRejectsWhatCannotBeStored) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const SwarmFrame two = Frame({0, 0}, {0, 0}, {0, 0}, {0, 0});

  Result<std::vector<std::uint8_t>> empty = EncodeFrames({});
  EXPECT_EQ(empty.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(empty.status().message(), HasSubstr("at least one frame"));

  EXPECT_THAT(EncodeFrames({Frame({}, {}, {}, {})}).status().message(), HasSubstr("at least one robot"));

  Result<std::vector<std::uint8_t>> ragged = EncodeFrames({two, Frame({0}, {0}, {0}, {0})});
  EXPECT_EQ(ragged.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(ragged.status().message(), HasSubstr("frame 1"));

  Result<std::vector<std::uint8_t>> not_finite = EncodeFrames({two, two, Frame({0, 0}, {0, 0}, {0, nan}, {0, 0})});
  EXPECT_EQ(not_finite.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(not_finite.status().message(), HasSubstr("frame 2 robot 1"));

  EXPECT_THAT(EncodeFrames({Frame({1e39, 0}, {0, 0}, {0, 0}, {0, 0})}).status().message(),
              HasSubstr("out-of-range"));
  EXPECT_THAT(EncodeFrames({two, two}, std::vector{1.0}).status().message(), HasSubstr("1 timestamps for 2 frames"));
  EXPECT_THAT(EncodeFrames({two}, std::vector{nan}).status().message(), HasSubstr("non-finite timestamp"));
}

TEST(FramesCodec, ValidateChecksSizeAgainstRobotsAndFrames) {
  Result<std::vector<std::uint8_t>> blob = EncodeFrames({Frame({1, 2}, {1, 2}, {1, 2}, {1, 2})}, std::vector{0.0});
  ASSERT_TRUE(blob.ok());
  EXPECT_TRUE(ValidateFramesBlob(*blob, 2, 1).ok());

  const Status wrong_robots = ValidateFramesBlob(*blob, 3, 1);
  EXPECT_EQ(wrong_robots.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(wrong_robots.message(), HasSubstr("frames_blob has 40 bytes, but 3 robots × 1 frames"));
  EXPECT_FALSE(ValidateFramesBlob(*blob, 1, 2).ok());
  EXPECT_FALSE(DecodeFrames(*blob, 2, 2).ok());
  EXPECT_THAT(ValidateFramesBlob(*blob, 0, 1).message(), HasSubstr("robots must be positive"));
  EXPECT_THAT(ValidateFramesBlob(*blob, 2, -1).message(), HasSubstr("frames must be positive"));
  // Counts so large that robots × frames × 16 overflows 64 bits are refused, not wrapped into a match.
  EXPECT_FALSE(ValidateFramesBlob({}, std::numeric_limits<int>::max(), std::numeric_limits<int>::max()).ok());
}

TEST(FramesCodec, ValidateFindsNonFiniteValuesInsideTheBlob) {
  Result<std::vector<std::uint8_t>> blob =
      EncodeFrames({Frame({1, 2}, {1, 2}, {1, 2}, {1, 2}), Frame({1, 2}, {1, 2}, {1, 2}, {1, 2})});
  ASSERT_TRUE(blob.ok());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Frame 1, robot 0, vy: offset (1·2 + 0)·16 + 12.
  std::memcpy(blob->data() + 2 * kBytesPerRobotFrame + 12, &nan, sizeof nan);
  const Status status = ValidateFramesBlob(*blob, 2, 2);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("frame 1 robot 0"));
}

}  // namespace
}  // namespace comot
