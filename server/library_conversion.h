// proto/comot/v1/library.proto ↔ the core's PlatformCatalog and LibraryManager types.
#pragma once

#include <string_view>

#include "comot/v1/library.pb.h"
#include "engine/common/status.h"
#include "engine/transfer/transfer_library.h"
#include "server/core/library_manager.h"
#include "server/core/platform_catalog.h"

namespace comot::server {

void ToProto(const PlatformInfo& platform, v1::Platform* out);

// The platform a CreatePlatform request describes. INVALID_ARGUMENT for a missing description, a
// bound left out, or a length_unit other than m, cm, mm or boid; the rest of the description is the
// core's to judge (PlatformCatalog::CreatePlatform).
Result<PlatformDescription> NewPlatformFromProto(const v1::CreatePlatformRequest& request);

// Library options from their wire names; empty names take the defaults the contract documents
// (robust, recognition, same_name, class_balanced, grounded). INVALID_ARGUMENT names the field and
// the choices: the view is "recognition" or "raw12", the two the contract offers.
Result<LibraryOptions> LibraryOptionsFromProto(std::string_view mode, std::string_view view,
                                               std::string_view selection, std::string_view balance,
                                               std::string_view configuration);

// What the stored record says about a version: everything but the mappings, which live in the
// library document itself.
void ToProto(const LibraryVersionInfo& version, v1::LibraryVersion* out);
// The same completed from the parsed library: mappings in both directions, and the document itself
// when `include_library_json`.
void ToProto(const LibraryVersionDetail& version, bool include_library_json, v1::LibraryVersion* out);

void ToProto(const ActivationChange& change, v1::SetActiveVersionResponse* out);
void ToProto(const ExportedLibrary& exported, v1::ExportLibraryResponse* out);

// INTERNAL when the record's metrics document is not the one GrowthRecorder writes.
Status ToProto(const GrowthRecord& record, v1::GrowthStep* out);

}  // namespace comot::server
