// The artefacts shipped in data/, embedded at build time. Empty views mean the artefact was absent
// when the binary was built.
#pragma once

#include <string_view>

namespace comot::embedded {

std::string_view PresetsJson();
std::string_view PlatformsJson();  // the robot platforms' descriptions (engine/platform/platform_json.h)
std::string_view KnowledgeBaseJson();
std::string_view PolicyJson();
std::string_view SourceStatisticsJson();

}  // namespace comot::embedded
