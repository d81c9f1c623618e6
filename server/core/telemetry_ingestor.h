// TelemetryIngestor: robot telemetry into the store — the TelemetryService. Every window is checked in
// full before anything is written (server/core/telemetry_window.h), its frames are stored compactly,
// and it is filed under a behaviour: the one it names by id, or the platform's behaviour with exactly
// its 11 parameters, created (origin "telemetry") when there is none. Finding or creating that
// behaviour and storing the window are one transaction, so a rejected window leaves no behaviour
// behind.
//
// Ingestion is idempotent on (gateway_id, sequence) through the store: a retried window is
// acknowledged as DUPLICATE and stored once; reusing a sequence for other data is ALREADY_EXISTS.
//
// Batches (a client stream) are judged window by window: a window that fails its checks is rejected
// on its own and the rest are stored together in one transaction. If the store itself refuses one of
// them (a reused sequence, an unknown behaviour id), that transaction rolls back and the batch is
// stored window by window instead, so one bad window never blocks the others — a gateway must be
// able to drop every acknowledged window from its buffer, whatever else it sent.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/common/status.h"
#include "server/core/core_observer.h"
#include "server/core/platform_catalog.h"
#include "server/core/telemetry_window.h"
#include "storage/store.h"

namespace comot {

struct WindowReceipt {
  std::string gateway_id;
  std::int64_t sequence = 0;
  WindowOutcome outcome = WindowOutcome::kRejected;
  Status rejection;               // why, for kRejected (code and message naming the field)
  std::int64_t window_id = 0;     // for kAccepted and kDuplicate
  std::int64_t behaviour_id = 0;  // the behaviour the window is filed under
};

class TelemetryIngestor {
 public:
  TelemetryIngestor(Store& store, PlatformCatalog& platforms, CoreObserver& observer)
      : store_(store), platforms_(platforms), observer_(observer) {}

  // One window: an accepted or duplicate receipt, or the rejection as the error (nothing stored):
  // NOT_FOUND for an unknown platform or behaviour, INVALID_ARGUMENT naming the bad field,
  // ALREADY_EXISTS for a sequence reused with other data.
  Result<WindowReceipt> IngestWindow(const TelemetryWindowInput& window);

  // A batch: one receipt per window, in order (see above for how rejections are isolated).
  std::vector<WindowReceipt> IngestBatch(std::span<const TelemetryWindowInput> windows);

  // The highest sequence stored for a gateway, or none: where a reconnecting gateway resumes.
  Result<std::optional<std::int64_t>> LastSequence(std::string_view gateway_id);

 private:
  void Report(const TelemetryWindowInput& window, const WindowReceipt& receipt);

  Store& store_;
  PlatformCatalog& platforms_;
  CoreObserver& observer_;
};

}  // namespace comot
