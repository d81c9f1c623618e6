// WindowSpool: the telemetry windows a gateway has produced but comotd has not yet acknowledged.
//
// The gateway appends every window here before sending it and forgets it once the server has
// acknowledged it (accepted, duplicate or rejected: any verdict means the server is done with it).
// On reconnect the server reports the highest sequence it holds (AcknowledgeThrough) and the
// gateway resends Unacknowledged(). Because uploads are idempotent on (gateway_id, sequence), a
// window sent twice costs a DUPLICATE, never a double count, so the spool errs towards resending.
//
// The spool is bounded: Append blocks while max_windows are held. That is the gateway's flow
// control: a slow or absent server slows the robots' producer instead of growing memory.
//
// With a path the spool is backed by an append-only file, so neither a dropped connection, a
// server restart nor a gateway restart loses a window. Records are written with one POSIX write()
// each, no stdio buffering: once Append returns, the window is in the kernel and survives a kill -9
// of the gateway. There is no fsync per record (the gateway produces thousands of windows per
// second, and an fsync costs milliseconds), so a power cut or kernel crash can lose the windows of
// the last few seconds; those are robot telemetry, not ledger entries.
//
// File format (integers little-endian):
//
//   file    := "COMOTSP1" record*
//   record  := kind:u8 length:u32 payload[length] checksum:u64
//   kind    := 1  window                 payload: a serialized comot.v1.TelemetryWindow
//            | 2  acknowledgement        payload: sequence:u64 (that window is done with)
//            | 3  acknowledged-through   payload: sequence:u64 (every window <= sequence is)
//   checksum = FNV-1a 64 of kind, length and payload as stored
//
// Open replays the records in order. A record that fails its checksum (or is otherwise malformed)
// is skipped and reported in problems(); the loader then resynchronises at the next offset where a
// valid record starts, so a flipped length byte loses one record, not the rest of the file.
// Whatever follows the last valid record (a record torn by a crash mid-write) is truncated away so
// that new records are appended to a clean file.
//
// Compaction keeps the file bounded: once it exceeds 1 MiB and at least half of it is dead
// (acknowledged windows and acknowledgements), it is rewritten as the header, one
// acknowledged-through record of last_sequence() (so the high-water mark survives) and the windows
// still held. When everything is acknowledged that is just the header and that one record. Open
// also compacts a file whose windows are all acknowledged. The rewrite goes to "<path>.compacting"
// and is renamed over the spool, so a crash during compaction leaves the old file or the new one,
// never a mix. Requiring half the file to be dead makes the copying amortised: each compaction
// copies no more bytes than it drops.
//
// An exclusive flock() on the file refuses a second gateway (or a second spool in the same
// process) on the same path, whose records would otherwise interleave.
//
// Thread-safe: every method may be called from any thread.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "comot/v1/telemetry.pb.h"
#include "engine/common/status.h"

namespace comot::gateway {

struct SpoolOptions {
  // The spool file; empty keeps the windows in memory only (lost with the process).
  std::string path;
  // Append blocks while this many windows are held. At least 1.
  size_t max_windows = 4096;
};

// A corrupt record found while loading: where it starts and what is wrong with it ("checksum
// mismatch", "truncated: declares 1400 payload bytes, only 12 follow"), for a log line such as
// "record at byte 1234: checksum mismatch".
struct SpoolProblem {
  uint64_t offset = 0;
  std::string what;
};

class WindowSpool {
 public:
  // Opens or creates the spool file (its parent directory must exist) and loads what it holds: the
  // windows not acknowledged and the highest sequence ever spooled. Corrupt or truncated records
  // are skipped and reported in problems(); the rest is kept. Fails only when options are invalid,
  // the file cannot be opened or locked, is not a spool (wrong file header; it is left untouched),
  // or cannot be read or repaired; the message names the path and the system error.
  static Result<std::unique_ptr<WindowSpool>> Open(SpoolOptions options);

  ~WindowSpool();
  WindowSpool(const WindowSpool&) = delete;
  WindowSpool& operator=(const WindowSpool&) = delete;

  // Holds `window`, writing it to the file first. Its sequence must be greater than
  // last_sequence() (INVALID_ARGUMENT naming both). Blocks while max_windows are held, until
  // acknowledgements make room or `give_up()` returns true (CANCELLED); give_up is polled at least
  // every 50 ms, without the spool's lock held, and an empty one never gives up. INTERNAL when the
  // file cannot be written; the window is then not held.
  Status Append(const v1::TelemetryWindow& window, const std::function<bool()>& give_up);
  // The same with the next sequence, last_sequence() + 1, chosen once there is room — so a mark
  // raised meanwhile (AcknowledgeThrough) is respected. Returns the sequence given to the window.
  Result<uint64_t> AppendNext(v1::TelemetryWindow window, const std::function<bool()>& give_up);

  // The server is done with window `sequence`. A no-op when it is not held.
  void Acknowledge(uint64_t sequence);
  // The server holds every window up to `sequence`: forgets them, and raises last_sequence() to
  // `sequence` if it is higher, so new windows continue above what the server already has.
  void AcknowledgeThrough(uint64_t sequence);
  // Neither can fail: if its record cannot be written, the window is still forgotten in memory;
  // after a restart it is merely resent and acknowledged as a duplicate.

  // The windows held, in sequence order: what to resend after a reconnect.
  std::vector<v1::TelemetryWindow> Unacknowledged() const;
  // The first `limit` windows held above `sequence`, in sequence order: the next batch to send
  // after the windows up to `sequence` went out, copied without copying the whole spool.
  std::vector<v1::TelemetryWindow> After(uint64_t sequence, size_t limit) const;

  // The highest sequence ever appended or acknowledged through, surviving restarts; 0 if none.
  uint64_t last_sequence() const;
  // Windows held.
  size_t size() const;
  // Serialized bytes of the windows held (all in memory).
  size_t bytes() const;
  // Current size of the spool file; 0 when memory only.
  uint64_t file_bytes() const;
  // What Open found corrupt, in file order; empty for a clean file. Fixed after Open.
  const std::vector<SpoolProblem>& problems() const { return problems_; }

 private:
  WindowSpool(SpoolOptions options, int fd);

  // Locks the file, checks its header, replays it, cuts off a damaged tail and compacts.
  Status Load();
  // Replays the file's records into the in-memory state, recording problems_. Returns the end of
  // the last valid record: whatever follows it is unusable.
  size_t Replay(std::string_view contents);

  // Writes one encoded record; file_bytes_ follows. A failed write is cut back off the file.
  Status WriteLocked(std::string_view record);
  // Waits until fewer than max_windows are held, polling give_up (CANCELLED naming `what`);
  // `admissible`, checked under the lock after every wait, may refuse the window first.
  Status WaitForRoomLocked(std::unique_lock<std::mutex>& lock, const std::function<bool()>& give_up,
                           const std::string& what, const std::function<Status()>& admissible);
  // The state changes behind both the live calls and Replay.
  void HoldLocked(uint64_t sequence, std::string serialized);
  void ForgetLocked(uint64_t sequence);
  void ForgetThroughLocked(uint64_t sequence);
  // After windows were forgotten: wakes blocked Appends and compacts a mostly dead file.
  void ForgottenLocked();

  // The size of the file CompactLocked would write.
  uint64_t CompactedSizeLocked() const;
  // True when compacting would at least halve a file above the threshold.
  bool MostlyDeadLocked() const;
  // Rewrites the file as header, acknowledged-through(last_sequence_) and the held windows.
  Status CompactLocked();

  const SpoolOptions options_;
  std::vector<SpoolProblem> problems_;

  mutable std::mutex mu_;
  std::condition_variable room_;  // signalled when windows are forgotten
  int fd_ = -1;                   // -1 when memory only
  std::map<uint64_t, std::string> held_;  // sequence -> serialized window
  size_t bytes_ = 0;
  uint64_t last_sequence_ = 0;
  uint64_t file_bytes_ = 0;
};

}  // namespace comot::gateway
