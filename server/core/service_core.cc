#include "server/core/service_core.h"

namespace comot {

ServiceCore::ServiceCore(Store& store, ServerArtefacts artefacts, const ServiceCoreOptions& options)
    : artefacts_(std::move(artefacts)),
      observer_(options.observer != nullptr ? *options.observer : silent_observer_),
      platforms_(store, artefacts_),
      cache_(store),
      telemetry_(store, platforms_, observer_),
      libraries_(store, artefacts_, platforms_, cache_, observer_),
      tuning_(store, artefacts_, platforms_, cache_, observer_),
      gateways_(platforms_, options.gateways),
      jobs_(store, artefacts_, platforms_, gateways_, observer_) {}

Result<std::unique_ptr<ServiceCore>> ServiceCore::Start(Store& store, ServerArtefacts artefacts,
                                                        ServiceCoreOptions options) {
  COMOT_RETURN_IF_ERROR(RecordArtefacts(artefacts, store));
  std::unique_ptr<ServiceCore> core(new ServiceCore(store, std::move(artefacts), options));
  if (Result<int> seeded = core->platforms_.SeedBundledPlatforms(); !seeded.ok()) return seeded.status();
  return core;
}

ServiceCore::~ServiceCore() { Shutdown(); }

void ServiceCore::Shutdown() {
  jobs_.Shutdown();
  gateways_.Shutdown();
}

}  // namespace comot
