// libFuzzer target: a platform description as JSON (engine/platform/platform_json.h) — one
// description as a client writes it for `comotctl server platforms create` and the store keeps it,
// and a {"platforms": [...]} file like data/platforms.json, which a server loads from its data
// directory — through both readers. What a reader accepts must be written (PlatformToJsonText) as
// text that reads back to a description written the same way: the store keeps that text and reads
// it on every start. Rejections are answers; a crash, a sanitizer report, a leak, a hang or a broken
// round trip is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/platform/platform_json.h"
#include "tests/reliability/fuzz/fuzz_check.h"

namespace {

void ExpectStoredFormReadsBack(const comot::PlatformDescription& platform) {
  const std::string stored = comot::PlatformToJsonText(platform);
  comot::Result<comot::PlatformDescription> again = comot::PlatformFromJsonText(stored);
  if (!again.ok()) comot::fuzz::Fail("an accepted description's stored form is refused: " + again.status().message());
  if (comot::PlatformToJsonText(*again) != stored) comot::fuzz::Fail("a stored description reads back as another: " + stored);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (comot::Result<comot::PlatformDescription> one = comot::PlatformFromJsonText(text); one.ok()) {
    ExpectStoredFormReadsBack(*one);
  }
  if (comot::Result<std::vector<comot::PlatformDescription>> file = comot::ParsePlatforms(text); file.ok()) {
    for (const comot::PlatformDescription& platform : *file) ExpectStoredFormReadsBack(platform);
  }
  return 0;
}
