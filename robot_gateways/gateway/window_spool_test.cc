// WindowSpool: windows are held until acknowledged, survive reopening and damaged files, Append
// is the gateway's flow control, and compaction keeps the file small. Real files, one fresh
// temporary directory per test.
#include "robot_gateways/gateway/window_spool.h"

#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace comot::gateway {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

constexpr uint64_t kHeaderSize = 8;
constexpr uint64_t kRecordOverhead = 13;  // kind, length, checksum
constexpr uint64_t kSequenceRecordSize = kRecordOverhead + 8;

// About 1.4 KB serialized, like a short real window.
v1::TelemetryWindow MakeWindow(uint64_t sequence) {
  v1::TelemetryWindow window;
  window.set_gateway_id("gateway-1");
  window.set_sequence(sequence);
  window.set_platform("pioneer3dx");
  for (int tick = 0; tick < 3; ++tick) {
    v1::Frame* frame = window.add_frames();
    frame->set_seconds(0.1 * tick + 0.05);
    for (int robot = 0; robot < 10; ++robot) {
      const double base = static_cast<double>(sequence) + robot + 0.25;
      v1::RobotState* state = frame->add_robots();
      state->set_x(base);
      state->set_y(base * 2);
      state->set_vx(base * 3);
      state->set_vy(base * 4);
      state->set_heading(base * 5);
    }
  }
  return window;
}

uint64_t RecordSize(uint64_t sequence) {
  return kRecordOverhead + MakeWindow(sequence).ByteSizeLong();
}

std::vector<uint64_t> Sequences(const std::vector<v1::TelemetryWindow>& windows) {
  std::vector<uint64_t> sequences;
  for (const v1::TelemetryWindow& window : windows) sequences.push_back(window.sequence());
  return sequences;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteFile(const std::string& path, const std::string& contents) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << contents;
}

class WindowSpoolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = ::testing::TempDir() + "window_spool_XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    path_ = dir_ + "/gateway.spool";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<WindowSpool> OpenSpool(size_t max_windows = 4096) {
    Result<std::unique_ptr<WindowSpool>> spool = WindowSpool::Open({path_, max_windows});
    EXPECT_TRUE(spool.ok()) << spool.status().message();
    return spool.ok() ? std::move(spool).value() : nullptr;
  }

  static void AppendAll(WindowSpool& spool, uint64_t first, uint64_t last) {
    for (uint64_t sequence = first; sequence <= last; ++sequence) {
      const Status status = spool.Append(MakeWindow(sequence), nullptr);
      EXPECT_TRUE(status.ok()) << status.message();
    }
  }

  std::string dir_;
  std::string path_;
};

TEST_F(WindowSpoolTest, MemoryOnlyHoldsWindowsInOrderUntilAcknowledged) {
  std::unique_ptr<WindowSpool> spool = *WindowSpool::Open({});
  AppendAll(*spool, 1, 4);
  EXPECT_EQ(spool->size(), 4u);
  EXPECT_EQ(spool->bytes(), 4 * MakeWindow(1).ByteSizeLong());
  EXPECT_EQ(spool->file_bytes(), 0u);
  EXPECT_EQ(spool->last_sequence(), 4u);

  spool->Acknowledge(2);
  spool->Acknowledge(2);   // already done with
  spool->Acknowledge(99);  // never held
  EXPECT_THAT(Sequences(spool->Unacknowledged()), ElementsAre(1, 3, 4));

  spool->AcknowledgeThrough(3);
  const std::vector<v1::TelemetryWindow> left = spool->Unacknowledged();
  ASSERT_THAT(Sequences(left), ElementsAre(4));
  EXPECT_EQ(left[0].SerializeAsString(), MakeWindow(4).SerializeAsString());
  EXPECT_EQ(spool->bytes(), MakeWindow(4).ByteSizeLong());

  AppendAll(*spool, 5, 7);
  EXPECT_THAT(Sequences(spool->After(4, 2)), ElementsAre(5, 6));  // a batch to send
  EXPECT_THAT(Sequences(spool->After(6, 10)), ElementsAre(7));
  EXPECT_THAT(spool->After(7, 10), IsEmpty());

  spool->AcknowledgeThrough(10);  // the server holds more than this spool ever sent
  EXPECT_EQ(spool->size(), 0u);
  EXPECT_EQ(spool->bytes(), 0u);
  EXPECT_EQ(spool->last_sequence(), 10u);
}

TEST_F(WindowSpoolTest, SequenceMustIncreaseAndTheErrorNamesBothNumbers) {
  std::unique_ptr<WindowSpool> spool = *WindowSpool::Open({});
  ASSERT_TRUE(spool->Append(MakeWindow(7), nullptr).ok());

  const Status same = spool->Append(MakeWindow(7), nullptr);
  EXPECT_EQ(same.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(same.message(),
              HasSubstr("window sequence 7 is not greater than the spool's last sequence 7"));
  const Status lower = spool->Append(MakeWindow(3), nullptr);
  EXPECT_THAT(lower.message(),
              HasSubstr("sequence 3 is not greater than the spool's last sequence 7"));

  spool->AcknowledgeThrough(20);
  EXPECT_THAT(spool->Append(MakeWindow(15), nullptr).message(), HasSubstr("last sequence 20"));
  EXPECT_TRUE(spool->Append(MakeWindow(21), nullptr).ok());
  EXPECT_THAT(Sequences(spool->Unacknowledged()), ElementsAre(21));
}

TEST_F(WindowSpoolTest, ZeroMaxWindowsIsRefused) {
  const Result<std::unique_ptr<WindowSpool>> spool = WindowSpool::Open({"", 0});
  EXPECT_EQ(spool.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(spool.status().message(), HasSubstr("max_windows"));
}

TEST_F(WindowSpoolTest, ReopenKeepsUnacknowledgedWindowsAndLastSequence) {
  uint64_t file_bytes = 0;
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    AppendAll(*spool, 1, 5);
    file_bytes = spool->file_bytes();
    EXPECT_EQ(file_bytes, ReadFile(path_).size());  // written through, nothing buffered
  }
  std::unique_ptr<WindowSpool> reopened = OpenSpool();
  EXPECT_THAT(reopened->problems(), IsEmpty());
  const std::vector<v1::TelemetryWindow> windows = reopened->Unacknowledged();
  ASSERT_THAT(Sequences(windows), ElementsAre(1, 2, 3, 4, 5));
  for (const v1::TelemetryWindow& window : windows) {
    EXPECT_EQ(window.SerializeAsString(), MakeWindow(window.sequence()).SerializeAsString());
  }
  EXPECT_EQ(reopened->last_sequence(), 5u);
  EXPECT_EQ(reopened->bytes(), 5 * MakeWindow(1).ByteSizeLong());
  EXPECT_EQ(reopened->file_bytes(), file_bytes);
}

TEST_F(WindowSpoolTest, AKilledGatewayLosesNoAppendedWindow) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    Result<std::unique_ptr<WindowSpool>> spool = WindowSpool::Open({path_});
    if (!spool.ok()) _exit(1);
    for (uint64_t sequence = 1; sequence <= 3; ++sequence) {
      if (!(*spool)->Append(MakeWindow(sequence), nullptr).ok()) _exit(1);
    }
    (*spool)->Acknowledge(2);
    raise(SIGKILL);  // kill -9 right after the calls return: no destructor, no flush
  }
  int wait_status = 0;
  ASSERT_EQ(waitpid(child, &wait_status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(wait_status) && WTERMSIG(wait_status) == SIGKILL);

  std::unique_ptr<WindowSpool> reopened = OpenSpool();
  EXPECT_THAT(reopened->problems(), IsEmpty());
  EXPECT_THAT(Sequences(reopened->Unacknowledged()), ElementsAre(1, 3));
  EXPECT_EQ(reopened->last_sequence(), 3u);
}

TEST_F(WindowSpoolTest, AcknowledgementsSurviveReopen) {
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    AppendAll(*spool, 1, 6);
    spool->Acknowledge(2);
    spool->Acknowledge(5);
    spool->AcknowledgeThrough(3);
  }
  std::unique_ptr<WindowSpool> reopened = OpenSpool();
  EXPECT_THAT(reopened->problems(), IsEmpty());
  EXPECT_THAT(Sequences(reopened->Unacknowledged()), ElementsAre(4, 6));
  EXPECT_EQ(reopened->last_sequence(), 6u);
}

TEST_F(WindowSpoolTest, AcknowledgedThroughOnAnEmptySpoolSurvivesCompactionAndReopen) {
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    spool->AcknowledgeThrough(41);
    EXPECT_EQ(spool->file_bytes(), kHeaderSize + kSequenceRecordSize);
  }
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    EXPECT_EQ(spool->last_sequence(), 41u);
    EXPECT_FALSE(spool->Append(MakeWindow(41), nullptr).ok());
    AppendAll(*spool, 42, 900);  // well over 1 MiB
    EXPECT_GT(spool->file_bytes(), uint64_t{1} << 20);
    spool->AcknowledgeThrough(5000);
    EXPECT_EQ(spool->file_bytes(), kHeaderSize + kSequenceRecordSize);  // compacted
    EXPECT_EQ(ReadFile(path_).size(), kHeaderSize + kSequenceRecordSize);
  }
  std::unique_ptr<WindowSpool> reopened = OpenSpool();
  EXPECT_THAT(reopened->problems(), IsEmpty());
  EXPECT_EQ(reopened->size(), 0u);
  EXPECT_EQ(reopened->last_sequence(), 5000u);
}

TEST_F(WindowSpoolTest, OpenCompactsAFileWhoseWindowsAreAllAcknowledged) {
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    AppendAll(*spool, 1, 3);
    for (uint64_t sequence = 1; sequence <= 3; ++sequence) spool->Acknowledge(sequence);
    EXPECT_GT(spool->file_bytes(), kHeaderSize + kSequenceRecordSize);  // too small to compact live
  }
  std::unique_ptr<WindowSpool> reopened = OpenSpool();
  EXPECT_EQ(reopened->file_bytes(), kHeaderSize + kSequenceRecordSize);
  EXPECT_EQ(reopened->last_sequence(), 3u);
  EXPECT_FALSE(std::filesystem::exists(path_ + ".compacting"));
}

TEST_F(WindowSpoolTest, AppendBlocksWhenFullUntilAnAcknowledgementMakesRoom) {
  std::unique_ptr<WindowSpool> spool = OpenSpool(/*max_windows=*/2);
  AppendAll(*spool, 1, 2);
  std::atomic<bool> returned{false};
  Status status = Status::Internal("not returned");
  std::thread producer([&] {
    status = spool->Append(MakeWindow(3), nullptr);
    returned = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(returned);
  EXPECT_EQ(spool->size(), 2u);

  spool->Acknowledge(1);
  producer.join();
  EXPECT_TRUE(status.ok()) << status.message();
  EXPECT_THAT(Sequences(spool->Unacknowledged()), ElementsAre(2, 3));
}

TEST_F(WindowSpoolTest, AppendNextNumbersAboveAMarkRaisedWhileItWaitedForRoom) {
  std::unique_ptr<WindowSpool> spool = OpenSpool(/*max_windows=*/1);
  Result<uint64_t> first = spool->AppendNext(MakeWindow(0), nullptr);
  ASSERT_TRUE(first.ok()) << first.status().message();
  EXPECT_EQ(*first, 1u);
  Result<uint64_t> second = Status::Internal("not returned");
  std::thread producer([&] { second = spool->AppendNext(MakeWindow(0), nullptr); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  spool->AcknowledgeThrough(50);  // a registration: the server holds more than this spool ever had
  producer.join();
  ASSERT_TRUE(second.ok()) << second.status().message();
  EXPECT_EQ(*second, 51u);
  const std::vector<v1::TelemetryWindow> held = spool->Unacknowledged();
  ASSERT_EQ(held.size(), 1u);
  EXPECT_EQ(held[0].sequence(), 51u);  // the window carries the sequence it was given
  spool.reset();
  EXPECT_EQ(OpenSpool()->last_sequence(), 51u);
}

TEST_F(WindowSpoolTest, AppendReturnsCancelledWhenGiveUpTurnsTrueWhileFull) {
  std::unique_ptr<WindowSpool> spool = OpenSpool(/*max_windows=*/1);
  AppendAll(*spool, 1, 1);
  std::atomic<bool> stop{false};
  std::atomic<int> polls{0};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    stop = true;
  });
  const auto start = std::chrono::steady_clock::now();
  const Status status = spool->Append(MakeWindow(2), [&] {
    ++polls;
    return stop.load();
  });
  const auto waited = std::chrono::steady_clock::now() - start;
  stopper.join();

  EXPECT_EQ(status.code(), Status::Code::kCancelled);
  EXPECT_THAT(status.message(), HasSubstr("window 2 not spooled"));
  EXPECT_GE(polls, 3);  // polled while waiting, not only once
  EXPECT_LT(waited, std::chrono::seconds(2));
  EXPECT_THAT(Sequences(spool->Unacknowledged()), ElementsAre(1));
  EXPECT_EQ(spool->last_sequence(), 1u);  // the refused window used up no sequence
}

TEST_F(WindowSpoolTest, AFlippedByteInTheMiddleRecordIsReportedWithItsOffsetAndTheOthersKept) {
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    AppendAll(*spool, 1, 3);
  }
  const uint64_t middle = kHeaderSize + RecordSize(1);
  std::string contents = ReadFile(path_);
  contents[middle + 5 + MakeWindow(2).ByteSizeLong() / 2] ^= 0x10;
  WriteFile(path_, contents);

  std::unique_ptr<WindowSpool> reopened = OpenSpool();
  ASSERT_EQ(reopened->problems().size(), 1u);
  EXPECT_EQ(reopened->problems()[0].offset, middle);
  EXPECT_EQ(reopened->problems()[0].what, "checksum mismatch");
  const std::vector<v1::TelemetryWindow> windows = reopened->Unacknowledged();
  ASSERT_THAT(Sequences(windows), ElementsAre(1, 3));
  EXPECT_EQ(windows[1].SerializeAsString(), MakeWindow(3).SerializeAsString());
  EXPECT_EQ(reopened->last_sequence(), 3u);
  EXPECT_EQ(reopened->file_bytes(), contents.size());  // the valid record after it is kept
}

TEST_F(WindowSpoolTest, ACorruptLengthLosesOnlyThatRecord) {
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    AppendAll(*spool, 1, 3);
  }
  const uint64_t middle = kHeaderSize + RecordSize(1);
  std::string contents = ReadFile(path_);
  contents[middle + 4] = 0x7f;  // the length's high byte: it now runs far past the end
  WriteFile(path_, contents);

  std::unique_ptr<WindowSpool> reopened = OpenSpool();
  ASSERT_EQ(reopened->problems().size(), 1u);
  EXPECT_EQ(reopened->problems()[0].offset, middle);
  EXPECT_THAT(reopened->problems()[0].what, HasSubstr("truncated"));
  EXPECT_THAT(Sequences(reopened->Unacknowledged()), ElementsAre(1, 3));
}

TEST_F(WindowSpoolTest, ATruncatedTailKeepsTheCompleteRecordsAndTheFileStaysUsable) {
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    AppendAll(*spool, 1, 3);
  }
  const uint64_t last = kHeaderSize + RecordSize(1) + RecordSize(2);
  std::filesystem::resize_file(path_, std::filesystem::file_size(path_) - 10);  // torn write

  {
    std::unique_ptr<WindowSpool> reopened = OpenSpool();
    ASSERT_EQ(reopened->problems().size(), 1u);
    EXPECT_EQ(reopened->problems()[0].offset, last);
    EXPECT_THAT(reopened->problems()[0].what, HasSubstr("truncated"));
    EXPECT_THAT(Sequences(reopened->Unacknowledged()), ElementsAre(1, 2));
    EXPECT_EQ(reopened->last_sequence(), 2u);
    EXPECT_EQ(reopened->file_bytes(), last);  // the torn record is cut off
    EXPECT_EQ(std::filesystem::file_size(path_), last);
    AppendAll(*reopened, 3, 4);
  }
  std::unique_ptr<WindowSpool> again = OpenSpool();
  EXPECT_THAT(again->problems(), IsEmpty());
  EXPECT_THAT(Sequences(again->Unacknowledged()), ElementsAre(1, 2, 3, 4));
}

TEST_F(WindowSpoolTest, AFileThatIsNotASpoolIsRefusedAndLeftUntouched) {
  const std::string notes = "shopping list: batteries, zip ties\n";
  WriteFile(path_, notes);
  const Result<std::unique_ptr<WindowSpool>> spool = WindowSpool::Open({path_});
  ASSERT_FALSE(spool.ok());
  EXPECT_EQ(spool.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(spool.status().message(), HasSubstr(path_ + " is not a window spool"));
  EXPECT_EQ(ReadFile(path_), notes);
}

TEST_F(WindowSpoolTest, AMissingDirectoryIsRefusedWithThePathAndTheReason) {
  const std::string path = dir_ + "/missing/gateway.spool";
  const Result<std::unique_ptr<WindowSpool>> spool = WindowSpool::Open({path});
  ASSERT_FALSE(spool.ok());
  EXPECT_EQ(spool.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(spool.status().message(), HasSubstr(path));
  EXPECT_THAT(spool.status().message(), HasSubstr("No such file or directory"));
}

TEST_F(WindowSpoolTest, ASecondSpoolOnTheSameFileIsRefusedWhileTheFirstIsOpen) {
  {
    std::unique_ptr<WindowSpool> first = OpenSpool();
    const Result<std::unique_ptr<WindowSpool>> second = WindowSpool::Open({path_});
    ASSERT_FALSE(second.ok());
    EXPECT_EQ(second.status().code(), Status::Code::kFailedPrecondition);
    EXPECT_THAT(second.status().message(), HasSubstr(path_));
  }
  EXPECT_TRUE(WindowSpool::Open({path_}).ok());
}

TEST_F(WindowSpoolTest, CompactionKeepsTheFileSmallAfterManyAcknowledgedWindows) {
  const uint64_t bound = (uint64_t{11} << 20) / 10 + RecordSize(1);
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    uint64_t largest = 0;
    for (uint64_t sequence = 1; sequence <= 5000; ++sequence) {
      ASSERT_TRUE(spool->Append(MakeWindow(sequence), nullptr).ok());
      spool->Acknowledge(sequence);
      largest = std::max(largest, spool->file_bytes());
    }
    EXPECT_LE(largest, bound);
    EXPECT_LE(std::filesystem::file_size(path_), bound);
  }
  std::unique_ptr<WindowSpool> reopened = OpenSpool();
  EXPECT_THAT(reopened->problems(), IsEmpty());
  EXPECT_EQ(reopened->size(), 0u);
  EXPECT_EQ(reopened->last_sequence(), 5000u);
  EXPECT_EQ(reopened->file_bytes(), kHeaderSize + kSequenceRecordSize);
}

TEST_F(WindowSpoolTest, CompactionKeepsTheFileSmallWhileAWindowIsAlwaysInFlight) {
  const uint64_t bound = (uint64_t{11} << 20) / 10 + RecordSize(1);
  {
    std::unique_ptr<WindowSpool> spool = OpenSpool();
    uint64_t largest = 0;
    for (uint64_t sequence = 1; sequence <= 5000; ++sequence) {
      ASSERT_TRUE(spool->Append(MakeWindow(sequence), nullptr).ok());
      spool->Acknowledge(sequence - 1);  // the spool never becomes empty
      largest = std::max(largest, spool->file_bytes());
    }
    EXPECT_LE(largest, bound);
  }
  std::unique_ptr<WindowSpool> reopened = OpenSpool();
  EXPECT_THAT(reopened->problems(), IsEmpty());
  const std::vector<v1::TelemetryWindow> windows = reopened->Unacknowledged();
  ASSERT_THAT(Sequences(windows), ElementsAre(5000));
  EXPECT_EQ(windows[0].SerializeAsString(), MakeWindow(5000).SerializeAsString());
  EXPECT_EQ(reopened->last_sequence(), 5000u);
}

}  // namespace
}  // namespace comot::gateway
