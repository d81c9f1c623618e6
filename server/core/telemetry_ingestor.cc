#include "server/core/telemetry_ingestor.h"

#include <cstdio>

#include "engine/common/fnv.h"
#include "server/core/stored_frames.h"
#include "storage/store_transaction.h"

namespace comot {
namespace {

// A stable name for a behaviour first seen in telemetry: the hash of its exact parameters.
std::string TelemetryBehaviourName(const SwarmParams& params) {
  std::string text;
  for (double v : params.values) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g,", v);
    text += buffer;
  }
  return "telemetry-" + HashHex(Fnv1a(text));
}

// A window ready to store: its row, and for a window named by parameters the behaviour to file it
// under when the platform has none with those parameters.
struct PreparedWindow {
  TelemetryWindow row;
  std::optional<BehaviourRecord> behaviour_if_new;
};

WindowReceipt Rejected(const TelemetryWindowInput& window, Status why) {
  return {window.gateway_id, window.sequence, WindowOutcome::kRejected, std::move(why), 0, 0};
}

Result<WindowReceipt> StoreWindow(StoreTransaction& t, const PreparedWindow& window) {
  TelemetryWindow row = window.row;
  if (window.behaviour_if_new) {
    const BehaviourRecord& wanted = *window.behaviour_if_new;
    Result<std::optional<BehaviourRecord>> found = t.FindBehaviourByParams(row.platform, wanted.params);
    if (!found.ok()) return found.status();
    if (found->has_value()) {
      row.behaviour_id = (*found)->id;
    } else {
      Result<BehaviourRecord> created = t.AddBehaviour(wanted);
      if (!created.ok()) return created.status();
      row.behaviour_id = created->id;
    }
  }
  Result<WindowAck> ack = t.InsertWindow(row);
  if (!ack.ok()) return ack.status();
  return WindowReceipt{
      row.gateway_id, row.sequence,   ack->newly_stored ? WindowOutcome::kAccepted : WindowOutcome::kDuplicate,
      Status::Ok(),   ack->window_id, *row.behaviour_id};
}

// Checks a window in full and encodes it; nothing is stored.
Result<PreparedWindow> Prepare(PlatformCatalog& platforms, const TelemetryWindowInput& window) {
  Result<PlatformDescription> platform = platforms.Description(window.platform);
  if (!platform.ok()) return platform.status();
  COMOT_RETURN_IF_ERROR(ValidateWindowInput(window, *platform));
  Result<std::vector<std::uint8_t>> blob = EncodeTrajectoryFrames(window.frames);
  if (!blob.ok()) return blob.status();

  PreparedWindow prepared;
  TelemetryWindow& row = prepared.row;
  row.platform = window.platform;
  row.behaviour_id = window.behaviour_id;
  row.gateway_id = window.gateway_id;
  row.sequence = window.sequence;
  row.robots = platform->agent_count;
  row.frames = static_cast<int>(window.frames.size());
  row.tick_seconds = window.tick_seconds > 0.0 ? window.tick_seconds : platform->tick_seconds;
  if (window.label && *window.label != "unlabelled") row.label = window.label;
  row.frames_blob = std::move(*blob);
  if (window.params) {
    prepared.behaviour_if_new = BehaviourRecord{0,
                                                window.platform,
                                                TelemetryBehaviourName(*window.params),
                                                "telemetry",
                                                window.label.value_or("unlabelled"),
                                                *window.params,
                                                0};
  }
  return prepared;
}

// Stores the windows in one transaction: all of them, or none and the first refusal.
Result<std::vector<WindowReceipt>> StoreTogether(Store& store, std::span<const PreparedWindow> windows) {
  std::vector<WindowReceipt> receipts;
  Status status = store.Transact([&](StoreTransaction& t) -> Status {
    receipts.clear();
    for (const PreparedWindow& window : windows) {
      Result<WindowReceipt> receipt = StoreWindow(t, window);
      if (!receipt.ok()) return receipt.status();
      receipts.push_back(std::move(*receipt));
    }
    return Status::Ok();
  });
  if (!status.ok()) return status;
  return receipts;
}

}  // namespace

Result<WindowReceipt> TelemetryIngestor::IngestWindow(const TelemetryWindowInput& window) {
  Result<PreparedWindow> prepared = Prepare(platforms_, window);
  Result<std::vector<WindowReceipt>> stored =
      prepared.ok() ? StoreTogether(store_, std::span<const PreparedWindow>(&*prepared, 1)) : prepared.status();
  if (!stored.ok()) {
    Report(window, Rejected(window, stored.status()));
    return stored.status();
  }
  Report(window, stored->front());
  return stored->front();
}

std::vector<WindowReceipt> TelemetryIngestor::IngestBatch(std::span<const TelemetryWindowInput> windows) {
  std::vector<WindowReceipt> receipts(windows.size());
  std::vector<PreparedWindow> prepared;
  std::vector<size_t> prepared_index;  // position in `windows` of each prepared window
  for (size_t i = 0; i < windows.size(); ++i) {
    Result<PreparedWindow> p = Prepare(platforms_, windows[i]);
    if (!p.ok()) {
      receipts[i] = Rejected(windows[i], p.status());
      continue;
    }
    prepared.push_back(std::move(*p));
    prepared_index.push_back(i);
  }
  if (Result<std::vector<WindowReceipt>> together = StoreTogether(store_, prepared); together.ok()) {
    for (size_t k = 0; k < prepared.size(); ++k) receipts[prepared_index[k]] = std::move((*together)[k]);
  } else {
    for (size_t k = 0; k < prepared.size(); ++k) {
      Result<std::vector<WindowReceipt>> alone =
          StoreTogether(store_, std::span<const PreparedWindow>(&prepared[k], 1));
      const TelemetryWindowInput& window = windows[prepared_index[k]];
      receipts[prepared_index[k]] = alone.ok() ? std::move(alone->front()) : Rejected(window, alone.status());
    }
  }
  for (size_t i = 0; i < windows.size(); ++i) Report(windows[i], receipts[i]);
  return receipts;
}

Result<std::optional<std::int64_t>> TelemetryIngestor::LastSequence(std::string_view gateway_id) {
  return store_.LastSequence(gateway_id);
}

void TelemetryIngestor::Report(const TelemetryWindowInput& window, const WindowReceipt& receipt) {
  const int robots = window.frames.empty() ? 0 : static_cast<int>(window.frames.front().swarm.size());
  observer_.OnWindowIngested(receipt.outcome, static_cast<int>(window.frames.size()), robots);
}

}  // namespace comot
