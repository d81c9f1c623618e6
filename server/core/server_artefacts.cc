#include "server/core/server_artefacts.h"

#include <exception>
#include <fstream>
#include <functional>
#include <sstream>

#include "data/bundled_data.h"
#include "engine/common/fnv.h"
#include "engine/platform/platform_json.h"

namespace comot {
namespace {

using EmbeddedText = std::string_view (*)();

Result<std::string> ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Result<std::string> LoadText(std::string_view name, EmbeddedText embedded,
                             const std::optional<std::filesystem::path>& data_dir) {
  if (data_dir) return ReadText(*data_dir / name);
  const std::string_view text = embedded();
  if (text.empty()) {
    return Status::FailedPrecondition(std::string(name) +
                                      " was not embedded in this build; make it (see README) or pass a data directory");
  }
  return std::string(text);
}

template <typename T>
Status Assign(Result<T> parsed, T& out) {
  if (!parsed.ok()) return parsed.status();
  out = std::move(*parsed);
  return Status::Ok();
}

Status CheckPresetsWithinBounds(const ServerArtefacts& artefacts) {
  for (const PlatformDescription& platform : artefacts.platforms) {
    for (const Preset& preset : artefacts.PresetsOf(platform.name)) {
      if (Status s = Validate(platform, preset.params); !s.ok()) {
        return Status::InvalidArgument(std::string(kPresetsFile) + ": preset " + platform.name + "." + preset.name +
                                       " does not fit its description in " + std::string(kPlatformsFile) + ": " +
                                       s.message());
      }
    }
  }
  return Status::Ok();
}

}  // namespace

Result<ServerArtefacts> ServerArtefacts::Load(const std::optional<std::filesystem::path>& data_dir) {
  ServerArtefacts a;
  // Reads one file, parses it into `a` and keeps its text; the knowledge base comes first because
  // the policy is checked against it.
  const auto load = [&](std::string_view name, EmbeddedText embedded,
                        const std::function<Status(const std::string&)>& parse) -> Status {
    Result<std::string> text = LoadText(name, embedded, data_dir);
    if (!text.ok()) return text.status();
    Status parsed;
    try {
      parsed = parse(*text);
    } catch (const std::exception& e) {  // a parser that throws on a wrongly typed field
      parsed = Status::InvalidArgument(e.what());
    }
    if (!parsed.ok()) return WithContext(std::string(name) + ": ", parsed);
    a.records.push_back({std::string(name), HashHex(Fnv1a(*text)), std::move(*text), 0});
    return Status::Ok();
  };
  COMOT_RETURN_IF_ERROR(load(kKnowledgeBaseFile, embedded::KnowledgeBaseJson, [&](const std::string& text) {
    return Assign(KnowledgeBase::FromJson(text), a.knowledge_base);
  }));
  COMOT_RETURN_IF_ERROR(load(kPolicyFile, embedded::PolicyJson, [&](const std::string& text) {
    return Assign(ComotPolicy::FromJson(text, a.knowledge_base, BoidPlatform()), a.policy);
  }));
  COMOT_RETURN_IF_ERROR(load(kSourceStatisticsFile, embedded::SourceStatisticsJson, [&](const std::string& text) {
    return Assign(SourceStatistics::FromJson(text), a.source_statistics);
  }));
  a.source_statistics_id = a.source_statistics.Id();
  COMOT_RETURN_IF_ERROR(load(kPresetsFile, embedded::PresetsJson,
                             [&](const std::string& text) { return Assign(ParsePresets(text), a.presets); }));
  COMOT_RETURN_IF_ERROR(load(kPlatformsFile, embedded::PlatformsJson,
                             [&](const std::string& text) { return Assign(ParsePlatforms(text), a.platforms); }));
  COMOT_RETURN_IF_ERROR(CheckPresetsWithinBounds(a));
  return a;
}

std::vector<Preset> ServerArtefacts::PresetsOf(std::string_view platform) const {
  return comot::PresetsOf(presets, platform);
}

const std::string& ServerArtefacts::TextOf(std::string_view file) const {
  static const std::string kNone;
  for (const ArtefactRecord& r : records) {
    if (r.name == file) return r.content;
  }
  return kNone;
}

Status RecordArtefacts(const ServerArtefacts& artefacts, Store& store) {
  for (const ArtefactRecord& record : artefacts.records) {
    if (Result<bool> put = store.PutArtefact(record); !put.ok()) return put.status();
  }
  return Status::Ok();
}

}  // namespace comot
