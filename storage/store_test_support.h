// What the storage tests share: a temporary directory per test (real SQLite files, removed
// afterwards), a settable clock, a fixture that opens a Store there and can close and reopen it, and
// builders for valid records that a test then breaks one field at a time.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <unistd.h>

#include "storage/frames_codec.h"
#include "storage/store.h"

namespace comot {

class TestTempDir {
 public:
  TestTempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("comot_storage_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  TestTempDir(const TestTempDir&) = delete;
  TestTempDir& operator=(const TestTempDir&) = delete;
  ~TestTempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override { Reopen(); }

  // Closes the store (if open) and opens the same file again, as a server restart would.
  void Reopen() {
    store_.reset();
    Result<std::unique_ptr<Store>> opened = Store::Open(db_path(), StoreOptions{[this] { return now_ms_.load(); }});
    ASSERT_TRUE(opened.ok()) << opened.status().message();
    store_ = std::move(*opened);
  }

  std::filesystem::path db_path() const { return dir_.path() / "var" / "comot.db"; }

  // A second, plain connection to the same file, as any other tool would open it.
  Database RawConnection() {
    Result<Database> database = Database::Open(db_path());
    EXPECT_TRUE(database.ok()) << database.status().message();
    return std::move(*database);
  }
  Store& store() { return *store_; }

  void CreatePlatform(const std::string& name) {
    Result<PlatformRecord> created = store_->CreatePlatform({name, R"({"robots": 8})", "[]", 0});
    ASSERT_TRUE(created.ok()) << created.status().message();
  }

  TestTempDir dir_;
  std::atomic<std::int64_t> now_ms_{1'700'000'000'000};
  std::unique_ptr<Store> store_;
};

inline SwarmParams TestParams(double base = 0.1) {
  SwarmParams params;
  for (int i = 0; i < kParamCount; ++i) params.values[static_cast<std::size_t>(i)] = base + i;
  return params;
}

// A window of `robots` × `frames` whose values depend on `seed`, so different seeds differ.
inline TelemetryWindow TestWindow(const std::string& platform, const std::string& gateway, std::int64_t sequence,
                                  int robots = 3, int frames = 4, float seed = 0.0f) {
  std::vector<SwarmFrame> swarm(static_cast<std::size_t>(frames));
  for (std::size_t f = 0; f < swarm.size(); ++f) {
    swarm[f].Resize(static_cast<std::size_t>(robots));
    for (std::size_t r = 0; r < swarm[f].size(); ++r) {
      const float value = seed + static_cast<float>(f) * 0.5f + static_cast<float>(r) * 0.25f;
      swarm[f].x[r] = value;
      swarm[f].y[r] = -value;
      swarm[f].vx[r] = value / 8.0f;
      swarm[f].vy[r] = 1.0f;
    }
  }
  Result<std::vector<std::uint8_t>> blob = EncodeFrames(swarm);
  EXPECT_TRUE(blob.ok()) << blob.status().message();
  TelemetryWindow window;
  window.platform = platform;
  window.gateway_id = gateway;
  window.sequence = sequence;
  window.robots = robots;
  window.frames = frames;
  window.tick_seconds = 0.1;
  window.frames_blob = blob.ok() ? *blob : std::vector<std::uint8_t>{};
  return window;
}

inline LibraryVersionRecord TestVersion(const std::string& platform, const std::string& note = "") {
  LibraryVersionRecord version;
  version.platform = platform;
  version.library_json = R"({"r2b": [1, 2], "b2r": [3]})";
  version.mode = "robust";
  version.view = "recognition";
  version.selection = "same_name";
  version.source_statistics_id = "boids-balanced-1";
  version.balance = "robot_share";
  version.configuration = "grounded";
  version.source_structured_share = 0.25;
  version.random_count = 6;
  version.collective_count = 2;
  version.window_count = 17;
  version.build_seconds = 0.125;
  version.robot_rows = 4320;
  version.mean_parameter_kld = 0.5;
  version.mean_feature_kld = 0.75;
  version.origin = "rebuild";
  version.note = note;
  return version;
}

}  // namespace comot
