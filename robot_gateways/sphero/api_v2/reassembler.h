// Reassembler: turns one robot's BLE notifications back into packets (docs/sphero-api-v2.md,
// "GATT": notifications split a packet anywhere, down to one byte each). SOP and EOP are always
// escaped inside a frame, so a SOP always starts one: a SOP before the previous frame's EOP
// means that frame was cut off, and it is dropped while reassembly restarts at the new SOP — gluing
// the two, as the public Python client does, is what gives its "bad checksum" errors with several
// BOLTs. Every byte lands in a decoded packet, a counted bad frame, the skipped count, or the current
// partial frame (unless DiscardPartialFrame drops it); nothing throws, and no input makes the buffer
// grow beyond the frame bound.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <vector>

#include "robot_gateways/sphero/api_v2/packet.h"

namespace comot::sphero {

struct ReassemblerCounters {
  uint64_t bytes_received = 0;
  uint64_t packets_decoded = 0;
  uint64_t bad_frames = 0;     // cut off, overlong, or failing Decode
  uint64_t skipped_bytes = 0;  // outside any frame: before a SOP, after an overlong frame
};

class Reassembler {
 public:
  // The largest frame API v2 produces for our commands is far below 512 bytes, SOP and EOP included.
  static constexpr size_t kDefaultMaxFrameBytes = 512;
  static constexpr size_t kDefaultProblemsKept = 8;

  // `max_frame_bytes` is raised to the smallest possible frame (7 bytes) if below it.
  explicit Reassembler(size_t max_frame_bytes = kDefaultMaxFrameBytes, size_t problems_kept = kDefaultProblemsKept);

  // The packets completed by `notification`, in order. Problems are counted and recorded instead.
  std::vector<Packet> Feed(std::span<const uint8_t> notification);

  // Forgets a partial frame without counting it, e.g. after a reconnect; counters stay.
  void DiscardPartialFrame();

  const ReassemblerCounters& counters() const { return counters_; }
  // The most recent problems, oldest first, at most `problems_kept`.
  const std::deque<std::string>& recent_problems() const { return recent_problems_; }
  // Bytes of the frame under way (SOP included); 0 between frames.
  size_t partial_frame_bytes() const { return frame_.size(); }

 private:
  void StartFrame();
  void DropFrame(std::string reason);
  void FinishFrame(std::vector<Packet>& out);
  void RecordProblem(std::string problem);

  size_t max_frame_bytes_;
  size_t problems_kept_;
  std::vector<uint8_t> frame_;  // empty when outside a frame
  ReassemblerCounters counters_;
  std::deque<std::string> recent_problems_;
};

}  // namespace comot::sphero
