// Telemetry windows: idempotent ingestion on (gateway id, sequence), listing and resume points.
#include <cmath>
#include <string>

#include "storage/filtered_reads.h"
#include "storage/frames_codec.h"
#include "storage/store.h"
#include "storage/transaction.h"
#include "storage/validation.h"

namespace comot {
namespace {

constexpr std::string_view kWindowColumns =
    "id, platform, behaviour_id, gateway_id, sequence, robots, frames, tick_seconds, label, frames_blob, "
    "received_at";

TelemetryWindow ReadWindow(const Statement& row) {
  TelemetryWindow window;
  window.id = row.ColumnInt64(0);
  window.platform = row.ColumnText(1);
  window.behaviour_id = row.ColumnOptionalInt64(2);
  window.gateway_id = row.ColumnText(3);
  window.sequence = row.ColumnInt64(4);
  window.robots = row.ColumnInt(5);
  window.frames = row.ColumnInt(6);
  window.tick_seconds = row.ColumnDouble(7);
  window.label = row.ColumnOptionalText(8);
  window.frames_blob = row.ColumnBlob(9);
  window.received_at_ms = row.ColumnInt64(10);
  return window;
}

Status ValidateWindowFields(const TelemetryWindow& window) {
  if (Status s = ValidateIdentifier("gateway_id", window.gateway_id); !s.ok()) return s;
  if (window.sequence < 0) {
    return Status::InvalidArgument("sequence must not be negative, got " + std::to_string(window.sequence));
  }
  if (!std::isfinite(window.tick_seconds) || window.tick_seconds <= 0.0) {
    return Status::InvalidArgument("tick_seconds must be positive and finite");
  }
  if (window.label) {
    if (Status s = ValidateOneOf("label", *window.label, kWindowLabels); !s.ok()) return s;
  }
  return ValidateFramesBlob(window.frames_blob, window.robots, window.frames);
}

// The first field in which a retried window differs from the stored one, or empty when they agree.
std::string FirstDifference(const TelemetryWindow& stored, const TelemetryWindow& retried) {
  if (stored.platform != retried.platform) return "platform";
  if (stored.behaviour_id != retried.behaviour_id) return "behaviour_id";
  if (stored.robots != retried.robots) return "robots";
  if (stored.frames != retried.frames) return "frames";
  if (stored.tick_seconds != retried.tick_seconds) return "tick_seconds";
  if (stored.label != retried.label) return "label";
  if (stored.frames_blob != retried.frames_blob) return "frames_blob";
  return {};
}

WindowScope ScopeOf(std::optional<std::int64_t> behaviour_id) {
  return behaviour_id ? WindowScope::kOneBehaviour : WindowScope::kPlatform;
}

void BindScope(Statement& query, std::string_view platform, std::optional<std::int64_t> behaviour_id) {
  query.BindAll(platform);
  if (behaviour_id) query.Bind(2, *behaviour_id);
}

}  // namespace

Result<WindowAck> Store::StoreWindowLocked(const TelemetryWindow& window) {
  if (Status s = ValidateWindowFields(window); !s.ok()) return s;
  if (Status s = RequirePlatformLocked(window.platform); !s.ok()) return s;
  if (window.behaviour_id) {
    Result<Statement> owner = database_.Prepare("SELECT platform FROM behaviours WHERE id = ?");
    if (!owner.ok()) return owner.status();
    owner->BindAll(*window.behaviour_id);
    Result<bool> found = owner->Step();
    if (!found.ok()) return found.status();
    if (!*found) return Status::NotFound("behaviour_id " + std::to_string(*window.behaviour_id) + " not found");
    if (owner->ColumnText(0) != window.platform) {
      return Status::InvalidArgument("behaviour_id " + std::to_string(*window.behaviour_id) +
                                     " belongs to platform '" + owner->ColumnText(0) + "', not '" +
                                     window.platform + "'");
    }
  }

  Result<Statement> existing = database_.Prepare("SELECT " + std::string(kWindowColumns) +
                                                 " FROM telemetry_windows WHERE gateway_id = ? AND sequence = ?");
  if (!existing.ok()) return existing.status();
  existing->BindAll(window.gateway_id, window.sequence);
  Result<bool> found = existing->Step();
  if (!found.ok()) return found.status();
  if (*found) {
    const TelemetryWindow stored = ReadWindow(*existing);
    const std::string difference = FirstDifference(stored, window);
    if (difference.empty()) return WindowAck{stored.id, false};
    return Status::AlreadyExists("gateway '" + window.gateway_id + "' already sent sequence " +
                                 std::to_string(window.sequence) + " with a different " + difference +
                                 "; a sequence number must not be reused for other data");
  }

  Result<Statement> insert = database_.Prepare(
      "INSERT INTO telemetry_windows (platform, behaviour_id, gateway_id, sequence, robots, frames, tick_seconds, "
      "label, frames_blob, received_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!insert.ok()) return insert.status();
  insert->BindAll(window.platform, window.behaviour_id, window.gateway_id, window.sequence, window.robots,
                  window.frames, window.tick_seconds, window.label, window.frames_blob, Now());
  if (Status s = insert->Run(); !s.ok()) return s;
  return WindowAck{database_.LastInsertRowId(), true};
}

Result<WindowAck> Store::InsertWindow(const TelemetryWindow& window) {
  std::lock_guard lock(mutex_);
  WindowAck ack;
  Status status = InTransaction(database_, [&]() -> Status {
    Result<WindowAck> stored = StoreWindowLocked(window);
    if (!stored.ok()) return stored.status();
    ack = *stored;
    return Status::Ok();
  });
  if (!status.ok()) return status;
  return ack;
}

Result<std::vector<WindowAck>> Store::InsertWindows(const std::vector<TelemetryWindow>& windows) {
  std::lock_guard lock(mutex_);
  std::vector<WindowAck> acks;
  acks.reserve(windows.size());
  Status status = InTransaction(database_, [&]() -> Status {
    for (std::size_t i = 0; i < windows.size(); ++i) {
      Result<WindowAck> stored = StoreWindowLocked(windows[i]);
      if (!stored.ok()) {
        return WithContext("window " + std::to_string(i) + " (gateway '" + windows[i].gateway_id +
                               "', sequence " + std::to_string(windows[i].sequence) + "): ",
                           stored.status());
      }
      acks.push_back(*stored);
    }
    return Status::Ok();
  });
  if (!status.ok()) return status;
  return acks;
}

Result<std::vector<TelemetryWindow>> Store::ListWindows(std::string_view platform,
                                                        std::optional<std::int64_t> behaviour_id) {
  std::lock_guard lock(mutex_);
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<Statement> query = database_.Prepare(SelectWindowsSql(kWindowColumns, ScopeOf(behaviour_id)));
  if (!query.ok()) return query.status();
  BindScope(*query, platform, behaviour_id);
  std::vector<TelemetryWindow> windows;
  for (;;) {
    Result<bool> row = query->Step();
    if (!row.ok()) return row.status();
    if (!*row) return windows;
    windows.push_back(ReadWindow(*query));
  }
}

Result<std::int64_t> Store::CountWindows(std::string_view platform, std::optional<std::int64_t> behaviour_id) {
  std::lock_guard lock(mutex_);
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<Statement> query = database_.Prepare(CountWindowsSql(ScopeOf(behaviour_id)));
  if (!query.ok()) return query.status();
  BindScope(*query, platform, behaviour_id);
  Result<bool> row = query->Step();
  if (!row.ok()) return row.status();
  return query->ColumnInt64(0);
}

Result<std::optional<std::int64_t>> Store::LastSequence(std::string_view gateway_id) {
  std::lock_guard lock(mutex_);
  if (Status s = ValidateIdentifier("gateway_id", gateway_id); !s.ok()) return s;
  Result<Statement> query = database_.Prepare("SELECT MAX(sequence) FROM telemetry_windows WHERE gateway_id = ?");
  if (!query.ok()) return query.status();
  query->BindAll(gateway_id);
  Result<bool> row = query->Step();
  if (!row.ok()) return row.status();
  return query->ColumnOptionalInt64(0);
}

}  // namespace comot
