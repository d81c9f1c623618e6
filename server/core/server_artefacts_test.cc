// ServerArtefacts: the embedded artefacts load and cross-check; a data directory replaces them, and
// every broken file is named in the error.
#include "server/core/server_artefacts.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "storage/store_test_support.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

// A data directory holding copies of the repository's data/ files.
class DataDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (std::string_view file :
         {kKnowledgeBaseFile, kPolicyFile, kSourceStatisticsFile, kPresetsFile, kPlatformsFile}) {
      std::filesystem::copy_file(std::filesystem::path(COMOT_SOURCE_DATA_DIR) / file, dir_.path() / file);
    }
  }
  void Write(std::string_view file, const std::string& text) { std::ofstream(dir_.path() / file) << text; }
  std::string Read(std::string_view file) {
    std::ifstream in(dir_.path() / file);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  TestTempDir dir_;
};

TEST(ServerArtefacts, TheEmbeddedArtefactsLoadAndFitTogether) {
  Result<ServerArtefacts> a = ServerArtefacts::Load(std::nullopt);
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->policy.knowledge_base_hash(), a->knowledge_base.HashHex());
  EXPECT_EQ(a->source_statistics_id, a->source_statistics.Id());
  ASSERT_EQ(a->platforms.size(), 2u);
  EXPECT_EQ(a->platforms[0].name, "pioneer3dx");
  EXPECT_EQ(a->platforms[1].name, "spherobolt");
  EXPECT_EQ(a->PresetsOf("spherobolt").size(), 12u);
  ASSERT_EQ(a->records.size(), 5u);
  for (const ArtefactRecord& r : a->records) {
    EXPECT_EQ(r.hash.size(), 16u) << r.name;
    EXPECT_FALSE(r.content.empty()) << r.name;
  }
  EXPECT_EQ(a->TextOf(kPlatformsFile), a->records.back().content);
}

TEST_F(DataDirTest, ADataDirectoryIsUsedInsteadOfTheEmbeddedFiles) {
  Result<ServerArtefacts> a = ServerArtefacts::Load(dir_.path());
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->TextOf(kPresetsFile), Read(kPresetsFile));
}

TEST_F(DataDirTest, EveryBrokenFileIsNamed) {
  const std::string policy = Read(kPolicyFile);
  Write(kPolicyFile, "{\"format\": 1}");
  EXPECT_THAT(ServerArtefacts::Load(dir_.path()).status().message(), HasSubstr("comot_policy.json: "));
  Write(kPolicyFile, policy);

  const std::string platforms = Read(kPlatformsFile);
  std::string narrowed = platforms;
  narrowed.replace(narrowed.find(R"("Rs": {"min": 5, "max": 100})"), 28, R"("Rs": {"min": 5, "max": 6})");
  Write(kPlatformsFile, narrowed);
  const Status outside = ServerArtefacts::Load(dir_.path()).status();
  EXPECT_THAT(outside.message(), HasSubstr("presets.json: preset spherobolt."));
  EXPECT_THAT(outside.message(), HasSubstr("Rs"));
  Write(kPlatformsFile, R"({"platforms": [{"name": "Bad Name"}]})");
  EXPECT_THAT(ServerArtefacts::Load(dir_.path()).status().message(), HasSubstr("platforms.json: platforms[0]."));

  std::filesystem::remove(dir_.path() / kPlatformsFile);
  const Status missing = ServerArtefacts::Load(dir_.path()).status();
  EXPECT_EQ(missing.code(), Status::Code::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr("platforms.json: cannot be read"));
}

}  // namespace
}  // namespace comot
