// The offline half of `comotctl server telemetry upload`: trajectory CSV → frames → windows, and the
// command's argument checks. The server half runs in tests/cli/comotctl_server_test.sh.
#include "clients/comotctl/server_telemetry.h"

#include <gtest/gtest.h>

#include "clients/comotctl/server_connection.h"

namespace comot::cli {
namespace {

// `frames` frames of `robots` robots, 0.25 s apart, as `comotctl platform run` writes them.
std::string Csv(int frames, int robots) {
  std::string csv = std::string(kTrajectoryCsvHeader) + "\n";
  for (int f = 0; f < frames; ++f) {
    for (int r = 1; r <= robots; ++r) {
      csv += std::to_string(0.25 * f) + "," + std::to_string(r) + "," + std::to_string(r) + ".5," +
             std::to_string(f) + ",0.1,-0.2,1.5\n";
    }
  }
  return csv;
}

std::string ErrorOf(std::string_view csv) {
  const Result<std::vector<v1::Frame>> frames = ParseTrajectoryCsv(csv);
  EXPECT_FALSE(frames.ok());
  return frames.ok() ? "" : frames.status().message();
}

TEST(TrajectoryCsv, GroupsRowsIntoFramesByTime) {
  const Result<std::vector<v1::Frame>> frames = ParseTrajectoryCsv(Csv(5, 3));
  ASSERT_TRUE(frames.ok()) << frames.status().message();
  ASSERT_EQ(frames->size(), 5u);
  for (size_t f = 0; f < frames->size(); ++f) {
    const v1::Frame& frame = (*frames)[f];
    EXPECT_DOUBLE_EQ(frame.seconds(), 0.25 * static_cast<double>(f));
    ASSERT_EQ(frame.robots_size(), 3);
    EXPECT_DOUBLE_EQ(frame.robots(1).x(), 2.5);
    EXPECT_DOUBLE_EQ(frame.robots(1).y(), static_cast<double>(f));
    EXPECT_DOUBLE_EQ(frame.robots(2).vx(), 0.1);
    EXPECT_DOUBLE_EQ(frame.robots(2).vy(), -0.2);
    EXPECT_DOUBLE_EQ(frame.robots(0).heading(), 1.5);
  }
}

TEST(TrajectoryCsv, AcceptsWindowsLineEndsAndBlankLines) {
  const Result<std::vector<v1::Frame>> frames =
      ParseTrajectoryCsv("seconds,robot,x,y,vx,vy,heading\r\n0,1,1,2,3,4,5\r\n\r\n0,2,1,2,3,4,5\r\n");
  ASSERT_TRUE(frames.ok()) << frames.status().message();
  ASSERT_EQ(frames->size(), 1u);
  EXPECT_EQ(frames->front().robots_size(), 2);
}

TEST(TrajectoryCsv, ErrorsNameLineAndColumn) {
  EXPECT_EQ(ErrorOf("tick,agent,x,y,vx,vy\n0,0,1,1,1,1\n"),
            "line 1, column 1: expected 'seconds' (the header is seconds,robot,x,y,vx,vy,heading, as "
            "`comotctl platform run` writes it)");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy\n"),
            "line 1, column 7: expected 'heading' (the header is seconds,robot,x,y,vx,vy,heading, as "
            "`comotctl platform run` writes it)");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n0,1,1,abc,1,1,1\n"),
            "line 2, column 4 (y): 'abc' is not a finite number");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n0,1,1,1,1,1,nan\n"),
            "line 2, column 7 (heading): 'nan' is not a finite number");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n0,1,1,1,1,1\n"),
            "line 2: expected 7 columns (seconds,robot,x,y,vx,vy,heading), found 6");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n0,0,1,1,1,x,1\n"),  // the first bad column counts
            "line 2, column 2 (robot): '0' is not a robot number (1, 2, ...)");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n0,2,1,1,1,1,1\n"),
            "line 2, column 2 (robot): robot 2 where robot 1 was expected (each frame lists robots 1, 2, ... in order)");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n0.5,1,1,1,1,1,1\n0.25,1,1,1,1,1,1\n"),
            "line 3, column 1 (seconds): time 0.25 s is before the previous frame's 0.5 s (rows must be in time order)");
  EXPECT_EQ(ErrorOf(""), "line 1: empty file (expected the header seconds,robot,x,y,vx,vy,heading)");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n"), "no data rows after the header");
}

TEST(TrajectoryCsv, EveryFrameHasTheFirstFramesRobots) {
  // Frame 2 stops after one robot (reported at its last row), frame 3 has one too many.
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n0,1,1,1,1,1,1\n0,2,1,1,1,1,1\n1,1,1,1,1,1,1\n2,1,1,1,1,1,1\n"),
            "line 4: the frame at 1 s ends at robot 1, the first frame has 2 robots");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n0,1,1,1,1,1,1\n1,1,1,1,1,1,1\n1,2,1,1,1,1,1\n"),
            "line 4, column 2 (robot): the frame at 1 s has more robots than the first frame (1)");
  EXPECT_EQ(ErrorOf("seconds,robot,x,y,vx,vy,heading\n0,1,1,1,1,1,1\n0,2,1,1,1,1,1\n1,1,1,1,1,1,1\n"),
            "line 4: the frame at 1 s ends at robot 1, the first frame has 2 robots");
}

TEST(TelemetryWindows, SplitInOrderWithConsecutiveSequencesAndAShorterLastWindow) {
  const std::vector<v1::Frame> frames = *ParseTrajectoryCsv(Csv(10, 2));
  v1::TelemetryWindow header;
  header.set_gateway_id("lab-recorder");
  header.set_platform("spherobolt");
  header.set_behaviour_id(7);
  header.set_label(v1::LABEL_COLLECTIVE);
  const std::vector<v1::TelemetryWindow> windows = SplitIntoWindows(header, frames, 4, 11);
  ASSERT_EQ(windows.size(), 3u);
  const int sizes[] = {4, 4, 2};
  for (size_t w = 0; w < windows.size(); ++w) {
    EXPECT_EQ(windows[w].sequence(), 11 + w);
    EXPECT_EQ(windows[w].gateway_id(), "lab-recorder");
    EXPECT_EQ(windows[w].platform(), "spherobolt");
    EXPECT_EQ(windows[w].behaviour_id(), 7);
    EXPECT_EQ(windows[w].label(), v1::LABEL_COLLECTIVE);
    ASSERT_EQ(windows[w].frames_size(), sizes[w]);
    EXPECT_DOUBLE_EQ(windows[w].frames(0).seconds(), 0.25 * 4.0 * static_cast<double>(w));
  }
}

TEST(TelemetryWindows, TheSameRecordingAlwaysGivesTheSameWindows) {
  // What makes a repeated upload a set of duplicates rather than new windows.
  const std::vector<v1::Frame> frames = *ParseTrajectoryCsv(Csv(9, 3));
  const v1::TelemetryWindow header;
  const std::vector<v1::TelemetryWindow> first = SplitIntoWindows(header, frames, 3, 1);
  const std::vector<v1::TelemetryWindow> second = SplitIntoWindows(header, frames, 3, 1);
  ASSERT_EQ(first.size(), second.size());
  for (size_t w = 0; w < first.size(); ++w) EXPECT_EQ(first[w].SerializeAsString(), second[w].SerializeAsString());
}

// Parses `args` (after the command name) into UploadOptions; returns CLI11's error text, "" if none.
std::string ParseUpload(std::vector<std::string> args, UploadOptions& options) {
  CLI::App upload("upload");
  AddUploadOptions(&upload, options);
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  try {
    upload.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(UploadArguments, ParseIntoOptions) {
  UploadOptions o;
  ASSERT_EQ(ParseUpload({__FILE__, "--platform", "spherobolt", "--gateway-id", "g1", "--preset", "SC1", "--params",
                         "Wa=0.5", "--label", "collective", "--window-frames", "20", "--first-sequence", "41"},
                        o),
            "");
  EXPECT_EQ(o.csv_path, __FILE__);
  EXPECT_EQ(o.platform, "spherobolt");
  EXPECT_EQ(o.gateway_id, "g1");
  EXPECT_EQ(o.configuration.preset, "SC1");
  EXPECT_EQ(o.configuration.params, "Wa=0.5");
  EXPECT_EQ(o.label, v1::LABEL_COLLECTIVE);
  EXPECT_EQ(o.window_frames, 20);
  EXPECT_EQ(o.first_sequence, 41u);
}

TEST(UploadArguments, DefaultsAreTenTickUnlabelledWindowsFromSequenceOne) {
  UploadOptions o;
  ASSERT_EQ(ParseUpload({__FILE__, "--platform", "p", "--gateway-id", "g", "--behaviour-id", "3"}, o), "");
  EXPECT_EQ(o.configuration.behaviour_id, 3);
  EXPECT_EQ(o.label, v1::LABEL_UNLABELLED);
  EXPECT_EQ(o.window_frames, 10);
  EXPECT_EQ(o.first_sequence, 1u);
}

TEST(UploadArguments, RejectsWhatCannotBeRight) {
  const std::vector<std::string> base = {__FILE__, "--platform", "p", "--gateway-id", "g"};
  const auto with = [&base](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    UploadOptions o;
    return ParseUpload(args, o);
  };
  EXPECT_NE(with({"--window-frames", "0"}), "");
  EXPECT_NE(with({"--window-frames", "4097"}), "");  // the server's limit per window
  EXPECT_NE(with({"--label", "swarming"}), "");
  EXPECT_NE(with({"--first-sequence", "0"}), "");   // sequences start at 1
  EXPECT_NE(with({"--behaviour-id", "3", "--preset", "SC1"}), "");
  EXPECT_NE(with({"--behaviour-id", "3", "--params", "Wa=1"}), "");
  UploadOptions o;
  EXPECT_NE(ParseUpload({"/no/such/file.csv", "--platform", "p", "--gateway-id", "g"}, o), "");
  EXPECT_NE(ParseUpload({__FILE__, "--gateway-id", "g"}, o), "");  // --platform is required
}

TEST(ServerErrors, CarryTheCodeNameTheServersMessageAndTheContractsExitCode) {
  const CommandError error = ServerError(grpc::Status(grpc::StatusCode::NOT_FOUND, "platform 'roomba' not found"));
  EXPECT_STREQ(error.what(), "server: NOT_FOUND: platform 'roomba' not found");
  EXPECT_EQ(error.exit_code(), 3);
}

}  // namespace
}  // namespace comot::cli
