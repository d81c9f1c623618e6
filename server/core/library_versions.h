// How a TransferLibrary becomes a stored version, shared by every path that makes one (rebuild,
// import, each growth step): the record's summary columns come from the library itself, and a library
// must fit this server — built against its boid source statistics and mapping a feature view its
// knowledge base can read — before it may be stored, or tuning through it would be meaningless.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/common/status.h"
#include "engine/transfer/transfer_library.h"
#include "server/core/server_artefacts.h"
#include "storage/records.h"

namespace comot {

// `window_count`: the telemetry windows of this server the library was built from (0 for an import,
// built elsewhere).
LibraryVersionRecord VersionRecordOf(const TransferLibrary& library, std::string origin,
                                     std::optional<std::string> job_id, std::string note, std::int64_t window_count);

// INVALID_ARGUMENT ("options.view: …") for options whose libraries could not feed the server's
// knowledge base; checked before any build time is spent.
Status ValidateLibraryOptions(const LibraryOptions& options, const ServerArtefacts& artefacts);

// FAILED_PRECONDITION when the library's source statistics are not the server's, or its view cannot
// feed the server's knowledge base.
Status CheckLibraryFitsServer(const TransferLibrary& library, const ServerArtefacts& artefacts);

}  // namespace comot
