// libFuzzer target: the stored frames blob (storage/frames_codec.h) as the store reads it back from a
// database file — bytes a damaged or foreign file can hold — with the robot and frame counts of its
// row. The first four input bytes are those counts (two little-endian int16: robots, frames, so
// zero and negative counts come up too), the rest is the blob. DecodeFrames and ValidateFramesBlob
// must agree with EncodeFrames: a blob is valid exactly when its decoded frames encode, and then they
// encode back to the same bytes. Rejections are answers; a crash, a sanitizer report, a leak, a hang
// or a broken round trip is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "storage/frames_codec.h"
#include "tests/reliability/fuzz/fuzz_check.h"

namespace {

int Int16At(const std::uint8_t* bytes) { return static_cast<std::int16_t>(bytes[0] | bytes[1] << 8); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const int robots = Int16At(data), frames = Int16At(data + 2);
  const std::span<const std::uint8_t> blob(data + 4, size - 4);
  const bool valid = comot::ValidateFramesBlob(blob, robots, frames).ok();
  comot::Result<comot::DecodedFrames> decoded = comot::DecodeFrames(blob, robots, frames);
  if (!decoded.ok()) {
    if (valid) comot::fuzz::Fail("a blob that validates does not decode: " + decoded.status().message());
    return 0;
  }
  comot::Result<std::vector<std::uint8_t>> encoded = comot::EncodeFrames(decoded->frames, decoded->seconds);
  if (encoded.ok() != valid) comot::fuzz::Fail(valid ? "a valid blob's frames do not encode: " + encoded.status().message()
                                                     : "an invalid blob's frames encode");
  if (valid && !std::equal(blob.begin(), blob.end(), encoded->begin(), encoded->end())) {
    comot::fuzz::Fail("a valid blob encodes back to other bytes");
  }
  return 0;
}
