#include "robot_gateways/sphero/api_v2/reassembler.h"

#include <algorithm>
#include <utility>

namespace comot::sphero {
namespace {

constexpr size_t kSmallestFrame = 7;  // SOP FLAGS DID CID SEQ CHK EOP

// The start of a frame in hex, enough to recognise it in a log without pasting 512 bytes there.
std::string Excerpt(std::span<const uint8_t> frame) {
  constexpr size_t kShown = 24;
  if (frame.size() <= kShown) return HexBytes(frame);
  return HexBytes(frame.first(kShown)) + " …";
}

}  // namespace

Reassembler::Reassembler(size_t max_frame_bytes, size_t problems_kept)
    : max_frame_bytes_(std::max(max_frame_bytes, kSmallestFrame)), problems_kept_(problems_kept) {
  frame_.reserve(max_frame_bytes_);
}

std::vector<Packet> Reassembler::Feed(std::span<const uint8_t> notification) {
  std::vector<Packet> packets;
  counters_.bytes_received += notification.size();
  for (uint8_t byte : notification) {
    if (byte == kStartOfPacket) {
      if (!frame_.empty()) {
        DropFrame("sphero frame: cut off by a new SOP (0x8D) after " + std::to_string(frame_.size()) +
                  " bytes without EOP: " + Excerpt(frame_));
      }
      StartFrame();
      continue;
    }
    if (frame_.empty()) {
      ++counters_.skipped_bytes;
      continue;
    }
    frame_.push_back(byte);
    if (byte == kEndOfPacket) {
      FinishFrame(packets);
    } else if (frame_.size() >= max_frame_bytes_) {
      // Even an EOP next would make the frame longer than the bound.
      DropFrame("sphero frame: longer than " + std::to_string(max_frame_bytes_) + " bytes without EOP");
    }
  }
  return packets;
}

void Reassembler::DiscardPartialFrame() { frame_.clear(); }

void Reassembler::StartFrame() {
  frame_.clear();
  frame_.push_back(kStartOfPacket);
}

void Reassembler::DropFrame(std::string reason) {
  ++counters_.bad_frames;
  frame_.clear();
  RecordProblem(std::move(reason));
}

void Reassembler::FinishFrame(std::vector<Packet>& out) {
  Result<Packet> packet = Decode(frame_);
  if (packet.ok()) {
    ++counters_.packets_decoded;
    out.push_back(*std::move(packet));
    frame_.clear();
  } else {
    DropFrame(packet.status().message() + " in " + Excerpt(frame_));
  }
}

void Reassembler::RecordProblem(std::string problem) {
  if (problems_kept_ == 0) return;
  if (recent_problems_.size() == problems_kept_) recent_problems_.pop_front();
  recent_problems_.push_back(std::move(problem));
}

}  // namespace comot::sphero
