// libFuzzer target: a transfer library document as a client imports it (LibraryService.ImportLibrary's
// library_json; `comotctl server library import`), through what LibraryManager::ImportLibrary does
// before it stores a version — TransferLibrary::FromJson, CheckLibraryFitsServer against the bundled
// knowledge base and source statistics, the version record (which re-serialises the library) — then
// what the server does with it once stored: the stored text must read back to the same library, and
// Tune maps a configuration both ways and a robot's feature row through it into the knowledge base.
// The request names the platform the document claims, as an export re-imported does; only the
// bundled platforms exist.
//
// Documents the server refuses are answers; a crash, a sanitizer report, a leak, a hang or a broken
// round trip is a finding.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "data/bundled_data.h"
#include "engine/platform/platform_json.h"
#include "engine/transfer/robot_recognition.h"
#include "engine/transfer/transfer_library.h"
#include "server/core/library_versions.h"
#include "server/core/server_artefacts.h"
#include "tests/reliability/fuzz/fuzz_check.h"

namespace {

template <typename T>
T Bundled(comot::Result<T> parsed, std::string_view file) {
  if (!parsed.ok()) comot::fuzz::Fail(std::string(file) + " does not parse: " + parsed.status().message());
  return *std::move(parsed);
}

// What CheckLibraryFitsServer reads of the artefacts: the knowledge base and the source statistics' id.
const comot::ServerArtefacts& Artefacts() {
  static const comot::ServerArtefacts artefacts = [] {
    comot::ServerArtefacts a;
    a.knowledge_base = Bundled(comot::KnowledgeBase::FromJson(comot::embedded::KnowledgeBaseJson()), "knowledge_base.json");
    a.source_statistics_id =
        Bundled(comot::SourceStatistics::FromJson(comot::embedded::SourceStatisticsJson()), "source_statistics.json").Id();
    a.platforms = Bundled(comot::ParsePlatforms(comot::embedded::PlatformsJson()), "platforms.json");
    return a;
  }();
  return artefacts;
}

const comot::PlatformDescription* FindPlatform(const std::string& name) {
  for (const comot::PlatformDescription& platform : Artefacts().platforms) {
    if (platform.name == name) return &platform;
  }
  return nullptr;
}

// What Tune does with the active library: the middle of the robot's bounds into boid space and back,
// and one robot feature row (x, y, vx, vy, ax, ay, sx, sy, cx, cy, nAC, nS) into the knowledge base.
void UseAsTuneDoes(const comot::TransferLibrary& library, const comot::PlatformDescription& robot) {
  comot::SwarmParams centre;
  for (int p = 0; p < comot::kParamCount; ++p) centre.values[p] = 0.5 * (robot.bounds[p].min + robot.bounds[p].max);
  const comot::SwarmParams boid = library.ConfigToBoids(centre, comot::BoidPlatform());
  (void)library.ConfigToRobot(boid, robot);
  const std::vector<double> row = {100, 80, 40, -10, 1, 2, 3, -4, 20, 15, 2, 1};
  (void)comot::RobotStructuredFraction(row, Artefacts().knowledge_base, &library);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace comot;
  const std::string_view document(reinterpret_cast<const char*>(data), size);
  Result<TransferLibrary> library = TransferLibrary::FromJson(document);
  if (!library.ok()) return 0;
  const PlatformDescription* platform = FindPlatform(library->platform);
  if (platform == nullptr || !CheckLibraryFitsServer(*library, Artefacts()).ok()) return 0;
  const LibraryVersionRecord record = VersionRecordOf(*library, "import", std::nullopt, "imported", 0);
  Result<TransferLibrary> stored = TransferLibrary::FromJson(record.library_json);
  if (!stored.ok()) fuzz::Fail("an imported library's stored text does not read back: " + stored.status().message());
  if (stored->ToJson() != record.library_json) fuzz::Fail("an imported library reads back as another library");
  UseAsTuneDoes(*stored, *platform);
  return 0;
}
