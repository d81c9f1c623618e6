// Artefacts the server loaded (knowledge base, policy, source statistics), kept by name and hash.
#include <string>

#include "storage/store.h"
#include "storage/validation.h"

namespace comot {

Result<bool> Store::PutArtefact(ArtefactRecord artefact) {
  std::lock_guard lock(mutex_);
  if (Status s = ValidateName("artefact name", artefact.name); !s.ok()) return s;
  if (Status s = ValidateName("artefact hash", artefact.hash); !s.ok()) return s;
  // One atomic statement: the upsert skips its update when the stored hash is the same, and RETURNING
  // yields a row only when a row was inserted or updated.
  Result<Statement> upsert = database_.Prepare(
      "INSERT INTO artefacts (name, hash, content, loaded_at) VALUES (?, ?, ?, ?) "
      "ON CONFLICT (name) DO UPDATE SET hash = excluded.hash, content = excluded.content, "
      "loaded_at = excluded.loaded_at WHERE hash <> excluded.hash "
      "RETURNING name");
  if (!upsert.ok()) return upsert.status();
  upsert->BindAll(artefact.name, artefact.hash, artefact.content, Now());
  Result<bool> changed = upsert->Step();
  if (!changed.ok()) return changed.status();
  // Steps to the end: outside a transaction that is where the write commits and a commit error shows.
  if (*changed) {
    if (Result<bool> done = upsert->Step(); !done.ok()) return done.status();
  }
  return *changed;
}

Result<ArtefactRecord> Store::GetArtefact(std::string_view name) {
  std::lock_guard lock(mutex_);
  Result<Statement> query = database_.Prepare("SELECT name, hash, content, loaded_at FROM artefacts WHERE name = ?");
  if (!query.ok()) return query.status();
  query->BindAll(name);
  Result<bool> found = query->Step();
  if (!found.ok()) return found.status();
  if (!*found) return Status::NotFound("artefact '" + std::string(name) + "' not found");
  return ArtefactRecord{query->ColumnText(0), query->ColumnText(1), query->ColumnText(2), query->ColumnInt64(3)};
}

}  // namespace comot
