// ServiceCore: comotd's one service core (the TF Serving shape) — plain C++ over the engine and the
// store that the gRPC services and the HTTP/JSON routes both call, so the two front ends cannot
// disagree. Each part mirrors one service of proto/comot/v1 and speaks engine and storage types;
// every call returns a Status/Result whose code maps to the wire (INVALID_ARGUMENT names the field,
// NOT_FOUND, ALREADY_EXISTS, FAILED_PRECONDITION, CANCELLED, INTERNAL) and whose message can be shown
// to the user as is.
//
//   platforms()  LibraryService: create/list/get platforms, behaviours
//   telemetry()  TelemetryService: idempotent window ingestion
//   libraries()  LibraryService: rebuild, versions, rollback, export/import, growth history
//   tuning()     TuningService: Tune through a library
//   jobs()       JobService + GrowLibrary: background growth, cancel, watch
//   gateways()   GatewayService: connected gateways and the runs growth sends them
//
// Start records the artefacts in the store and seeds the bundled robot platforms on first start.
// All parts are thread-safe. Shutdown (also run by the destructor) cancels running jobs, joins their
// workers and disconnects gateways; the store must outlive the core.
#pragma once

#include <memory>

#include "engine/common/status.h"
#include "server/core/core_observer.h"
#include "server/core/gateway_hub.h"
#include "server/core/job_runner.h"
#include "server/core/library_cache.h"
#include "server/core/library_manager.h"
#include "server/core/library_tuner.h"
#include "server/core/platform_catalog.h"
#include "server/core/server_artefacts.h"
#include "server/core/telemetry_ingestor.h"
#include "storage/store.h"

namespace comot {

struct ServiceCoreOptions {
  GatewayHubOptions gateways;
  CoreObserver* observer = nullptr;  // not owned; none: nothing is reported
};

class ServiceCore {
 public:
  static Result<std::unique_ptr<ServiceCore>> Start(Store& store, ServerArtefacts artefacts,
                                                    ServiceCoreOptions options = {});
  ServiceCore(const ServiceCore&) = delete;
  ServiceCore& operator=(const ServiceCore&) = delete;
  ~ServiceCore();

  PlatformCatalog& platforms() { return platforms_; }
  TelemetryIngestor& telemetry() { return telemetry_; }
  LibraryManager& libraries() { return libraries_; }
  LibraryTuner& tuning() { return tuning_; }
  JobRunner& jobs() { return jobs_; }
  GatewayHub& gateways() { return gateways_; }
  const ServerArtefacts& artefacts() const { return artefacts_; }

  void Shutdown();

 private:
  ServiceCore(Store& store, ServerArtefacts artefacts, const ServiceCoreOptions& options);

  const ServerArtefacts artefacts_;
  CoreObserver silent_observer_;
  CoreObserver& observer_;
  PlatformCatalog platforms_;
  LibraryCache cache_;
  TelemetryIngestor telemetry_;
  LibraryManager libraries_;
  LibraryTuner tuning_;
  GatewayHub gateways_;
  JobRunner jobs_;  // last: its workers use everything above, so it stops first
};

}  // namespace comot
