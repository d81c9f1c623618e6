// WindowSpool: see window_spool.h for the file format and why it is shaped so.
#include "robot_gateways/gateway/window_spool.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <limits>
#include <utility>

#include "engine/common/fnv.h"

namespace comot::gateway {
namespace {

constexpr std::string_view kFileHeader = "COMOTSP1";
// Files above this are compacted once mostly dead: small enough to keep the spool a few MiB on
// disk, large enough that a compaction happens once per hundreds of windows, not per ack.
constexpr uint64_t kCompactionThreshold = uint64_t{1} << 20;
constexpr auto kGiveUpPoll = std::chrono::milliseconds(50);

enum RecordKind : uint8_t { kWindow = 1, kAcknowledgement = 2, kAcknowledgedThrough = 3 };
constexpr size_t kRecordOverhead = 1 + 4 + 8;  // kind, length, checksum
constexpr size_t kSequenceRecordSize = kRecordOverhead + 8;

void PutFixed(std::string* out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

uint64_t GetFixed(std::string_view in, size_t offset, int bytes) {
  uint64_t value = 0;
  for (int i = 0; i < bytes; ++i) {
    value |= uint64_t{static_cast<unsigned char>(in[offset + i])} << (8 * i);
  }
  return value;
}

std::string EncodeRecord(RecordKind kind, std::string_view payload) {
  std::string record;
  record.reserve(kRecordOverhead + payload.size());
  record.push_back(static_cast<char>(kind));
  PutFixed(&record, payload.size(), 4);  // protobuf messages stay below 2 GiB
  record.append(payload);
  PutFixed(&record, Fnv1a(record), 8);
  return record;
}

std::string EncodeSequenceRecord(RecordKind kind, uint64_t sequence) {
  std::string payload;
  PutFixed(&payload, sequence, 8);
  return EncodeRecord(kind, payload);
}

struct Record {
  RecordKind kind;
  uint64_t sequence;         // of the window, or the one acknowledged (through)
  std::string_view payload;  // the serialized window
  size_t end;                // offset just past the record
};

// The record starting at `offset` of `file`, or what is wrong with it.
Result<Record> ParseRecord(std::string_view file, size_t offset) {
  const size_t remaining = file.size() - offset;
  if (remaining < kRecordOverhead) {
    return Status::InvalidArgument("truncated: " + std::to_string(remaining) +
                                   " bytes left, a record takes at least 13");
  }
  const auto kind = static_cast<uint8_t>(file[offset]);
  if (kind < kWindow || kind > kAcknowledgedThrough) {
    return Status::InvalidArgument("unknown record kind " + std::to_string(kind));
  }
  const uint64_t length = GetFixed(file, offset + 1, 4);
  if (length > remaining - kRecordOverhead) {
    return Status::InvalidArgument("truncated: declares " + std::to_string(length) +
                                   " payload bytes, only " +
                                   std::to_string(remaining - kRecordOverhead) + " follow");
  }
  const std::string_view checked = file.substr(offset, 5 + length);
  if (Fnv1a(checked) != GetFixed(file, offset + 5 + length, 8)) {
    return Status::InvalidArgument("checksum mismatch");
  }
  Record record{static_cast<RecordKind>(kind), 0, checked.substr(5),
                offset + kRecordOverhead + length};
  if (kind == kWindow) {
    v1::TelemetryWindow window;
    if (!window.ParseFromArray(record.payload.data(), static_cast<int>(record.payload.size()))) {
      return Status::InvalidArgument("window payload does not parse");
    }
    record.sequence = window.sequence();
  } else if (length == 8) {
    record.sequence = GetFixed(record.payload, 0, 8);
  } else {
    return Status::InvalidArgument("acknowledgement of " + std::to_string(length) +
                                   " bytes, expected 8");
  }
  return record;
}

// The first offset from `offset` on where a valid record starts; file.size() if none. A 64-bit
// checksum makes a false start in the damaged bytes practically impossible.
size_t NextRecordOffset(std::string_view file, size_t offset) {
  while (offset < file.size() && !ParseRecord(file, offset).ok()) ++offset;
  return offset;
}

std::string SystemError(std::string_view what, const std::string& path, int error) {
  return std::string(what) + " " + path + ": " + std::strerror(error);
}

// Writes all of `bytes`; returns 0 or the errno of the failure.
int WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    bytes.remove_prefix(static_cast<size_t>(written));
  }
  return 0;
}

Result<std::string> ReadAll(int fd, const std::string& path) {
  std::string contents;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      return Status::Internal(SystemError("cannot read spool file", path, errno));
    }
    if (got == 0) return contents;
    contents.append(buffer, static_cast<size_t>(got));
  }
}

}  // namespace

Result<std::unique_ptr<WindowSpool>> WindowSpool::Open(SpoolOptions options) {
  if (options.max_windows == 0) {
    return Status::InvalidArgument("spool max_windows must be at least 1");
  }
  if (options.path.empty()) {
    return std::unique_ptr<WindowSpool>(new WindowSpool(std::move(options), -1));
  }
  const int fd = ::open(options.path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status::InvalidArgument(SystemError("cannot open spool file", options.path, errno));
  }
  // The spool owns fd from here on: every return below closes it.
  std::unique_ptr<WindowSpool> spool(new WindowSpool(std::move(options), fd));
  COMOT_RETURN_IF_ERROR(spool->Load());
  return spool;
}

WindowSpool::WindowSpool(SpoolOptions options, int fd) : options_(std::move(options)), fd_(fd) {}

WindowSpool::~WindowSpool() {
  if (fd_ >= 0) ::close(fd_);
}

Status WindowSpool::Load() {
  const std::string& path = options_.path;
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) {
      return Status::FailedPrecondition("spool file " + path +
                                        " is in use by another spool (another gateway?)");
    }
    return Status::Internal(SystemError("cannot lock spool file", path, errno));
  }
  Result<std::string> contents = ReadAll(fd_, path);
  if (!contents.ok()) return contents.status();

  // Nobody else can reach the spool yet; the lock is for the *Locked functions' contract.
  std::lock_guard lock(mu_);
  if (contents->size() < kFileHeader.size() && kFileHeader.starts_with(*contents)) {
    // A new file, or a header torn by a crash right after creating it: start afresh.
    if (::ftruncate(fd_, 0) != 0) {
      return Status::Internal(SystemError("cannot reset spool file", path, errno));
    }
    if (const int error = WriteAll(fd_, kFileHeader); error != 0) {
      return Status::Internal(SystemError("cannot write spool file", path, error));
    }
    file_bytes_ = kFileHeader.size();
    return Status::Ok();
  }
  if (!contents->starts_with(kFileHeader)) {
    return Status::InvalidArgument(path + " is not a window spool: it does not start with \"" +
                                   std::string(kFileHeader) + "\"");
  }

  file_bytes_ = contents->size();
  if (const size_t valid_end = Replay(*contents); valid_end < file_bytes_) {
    if (::ftruncate(fd_, static_cast<off_t>(valid_end)) != 0) {
      return Status::Internal(SystemError("cannot cut the damaged tail off", path, errno));
    }
    file_bytes_ = valid_end;
  }
  if (MostlyDeadLocked() || (held_.empty() && file_bytes_ > CompactedSizeLocked())) {
    // A failed compaction leaves a valid file, only a larger one: not worth refusing to start.
    CompactLocked();
  }
  return Status::Ok();
}

size_t WindowSpool::Replay(std::string_view contents) {
  size_t valid_end = kFileHeader.size();
  size_t offset = valid_end;
  while (offset < contents.size()) {
    const Result<Record> record = ParseRecord(contents, offset);
    if (!record.ok()) {
      problems_.push_back({offset, record.status().message()});
      offset = NextRecordOffset(contents, offset + 1);
      continue;
    }
    switch (record->kind) {
      case kWindow:
        HoldLocked(record->sequence, std::string(record->payload));
        break;
      case kAcknowledgement:
        ForgetLocked(record->sequence);
        break;
      case kAcknowledgedThrough:
        ForgetThroughLocked(record->sequence);
        break;
    }
    offset = valid_end = record->end;
  }
  return valid_end;
}

Status WindowSpool::WaitForRoomLocked(std::unique_lock<std::mutex>& lock, const std::function<bool()>& give_up,
                                      const std::string& what, const std::function<Status()>& admissible) {
  while (true) {
    COMOT_RETURN_IF_ERROR(admissible());
    if (held_.size() < options_.max_windows) return Status::Ok();
    // Unlocked, so a give_up that looks at the spool (or at anything else) cannot deadlock.
    lock.unlock();
    const bool stop = give_up && give_up();
    lock.lock();
    if (stop) {
      return Status::Cancelled(what + " not spooled: gave up waiting while the spool holds " +
                               std::to_string(held_.size()) + " unacknowledged windows");
    }
    room_.wait_for(lock, kGiveUpPoll);
  }
}

Status WindowSpool::Append(const v1::TelemetryWindow& window,
                           const std::function<bool()>& give_up) {
  const uint64_t sequence = window.sequence();
  std::string serialized = window.SerializeAsString();
  std::unique_lock lock(mu_);
  // The sequence is checked again after every wait: AcknowledgeThrough may have raised the mark.
  COMOT_RETURN_IF_ERROR(WaitForRoomLocked(lock, give_up, "window " + std::to_string(sequence), [&] {
    if (sequence > last_sequence_) return Status::Ok();
    return Status::InvalidArgument("window sequence " + std::to_string(sequence) +
                                   " is not greater than the spool's last sequence " + std::to_string(last_sequence_));
  }));
  COMOT_RETURN_IF_ERROR(WriteLocked(EncodeRecord(kWindow, serialized)));
  HoldLocked(sequence, std::move(serialized));
  return Status::Ok();
}

Result<uint64_t> WindowSpool::AppendNext(v1::TelemetryWindow window, const std::function<bool()>& give_up) {
  std::unique_lock lock(mu_);
  COMOT_RETURN_IF_ERROR(WaitForRoomLocked(lock, give_up, "the next window", [] { return Status::Ok(); }));
  const uint64_t sequence = last_sequence_ + 1;
  window.set_sequence(sequence);
  std::string serialized = window.SerializeAsString();
  COMOT_RETURN_IF_ERROR(WriteLocked(EncodeRecord(kWindow, serialized)));
  HoldLocked(sequence, std::move(serialized));
  return sequence;
}

void WindowSpool::Acknowledge(uint64_t sequence) {
  std::lock_guard lock(mu_);
  if (!held_.contains(sequence)) return;
  WriteLocked(EncodeSequenceRecord(kAcknowledgement, sequence));  // a failure only means a resend
  ForgetLocked(sequence);
  ForgottenLocked();
}

void WindowSpool::AcknowledgeThrough(uint64_t sequence) {
  std::lock_guard lock(mu_);
  const bool forgets = !held_.empty() && held_.begin()->first <= sequence;
  if (!forgets && sequence <= last_sequence_) return;  // would change nothing
  WriteLocked(EncodeSequenceRecord(kAcknowledgedThrough, sequence));  // as in Acknowledge
  ForgetThroughLocked(sequence);
  ForgottenLocked();
}

std::vector<v1::TelemetryWindow> WindowSpool::Unacknowledged() const {
  return After(0, std::numeric_limits<size_t>::max());
}

std::vector<v1::TelemetryWindow> WindowSpool::After(uint64_t sequence, size_t limit) const {
  std::lock_guard lock(mu_);
  std::vector<v1::TelemetryWindow> windows;
  for (auto held = held_.upper_bound(sequence); held != held_.end() && windows.size() < limit;
       ++held) {
    // Every held window parses: Append serialized it, or Replay parsed it.
    windows.emplace_back().ParseFromString(held->second);
  }
  return windows;
}

uint64_t WindowSpool::last_sequence() const {
  std::lock_guard lock(mu_);
  return last_sequence_;
}

size_t WindowSpool::size() const {
  std::lock_guard lock(mu_);
  return held_.size();
}

size_t WindowSpool::bytes() const {
  std::lock_guard lock(mu_);
  return bytes_;
}

uint64_t WindowSpool::file_bytes() const {
  std::lock_guard lock(mu_);
  return file_bytes_;
}

Status WindowSpool::WriteLocked(std::string_view record) {
  if (fd_ < 0) return Status::Ok();
  if (const int error = WriteAll(fd_, record); error != 0) {
    // Cut a partial record back off, so the next one starts where a reader expects a record.
    if (::ftruncate(fd_, static_cast<off_t>(file_bytes_)) != 0) {
      // Then the partial record stays; Open skips it and resynchronises at the next one.
    }
    return Status::Internal(SystemError("cannot write to spool file", options_.path, error));
  }
  file_bytes_ += record.size();
  return Status::Ok();
}

void WindowSpool::HoldLocked(uint64_t sequence, std::string serialized) {
  last_sequence_ = std::max(last_sequence_, sequence);
  std::string& slot = held_[sequence];
  bytes_ = bytes_ - slot.size() + serialized.size();
  slot = std::move(serialized);
}

void WindowSpool::ForgetLocked(uint64_t sequence) {
  const auto found = held_.find(sequence);
  if (found == held_.end()) return;
  bytes_ -= found->second.size();
  held_.erase(found);
}

void WindowSpool::ForgetThroughLocked(uint64_t sequence) {
  last_sequence_ = std::max(last_sequence_, sequence);
  const auto end = held_.upper_bound(sequence);
  for (auto it = held_.begin(); it != end; ++it) bytes_ -= it->second.size();
  held_.erase(held_.begin(), end);
}

void WindowSpool::ForgottenLocked() {
  room_.notify_all();
  // A failed compaction leaves the file valid and is retried at the next acknowledgement.
  if (MostlyDeadLocked()) CompactLocked();
}

uint64_t WindowSpool::CompactedSizeLocked() const {
  return kFileHeader.size() + (last_sequence_ > 0 ? kSequenceRecordSize : 0) + bytes_ +
         held_.size() * kRecordOverhead;
}

bool WindowSpool::MostlyDeadLocked() const {
  return file_bytes_ > kCompactionThreshold && CompactedSizeLocked() <= file_bytes_ / 2;
}

Status WindowSpool::CompactLocked() {
  const std::string temp_path = options_.path + ".compacting";
  const int fd =
      ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Internal(SystemError("cannot create", temp_path, errno));
  std::string image(kFileHeader);
  image.reserve(CompactedSizeLocked());
  // The mark goes first: replayed after the windows it would acknowledge them.
  if (last_sequence_ > 0) image += EncodeSequenceRecord(kAcknowledgedThrough, last_sequence_);
  for (const auto& [sequence, serialized] : held_) image += EncodeRecord(kWindow, serialized);

  // Locked before the rename makes it the spool, so no other process can take it over.
  int error = ::flock(fd, LOCK_EX | LOCK_NB) == 0 ? WriteAll(fd, image) : errno;
  if (error == 0 && std::rename(temp_path.c_str(), options_.path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::close(fd);
    ::unlink(temp_path.c_str());
    return Status::Internal(SystemError("cannot compact spool file", options_.path, error));
  }
  ::close(fd_);
  fd_ = fd;
  file_bytes_ = image.size();
  return Status::Ok();
}

}  // namespace comot::gateway
