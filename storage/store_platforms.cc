// Platforms, their behaviours, and first-start seeding.
#include <string>

#include "storage/filtered_reads.h"
#include "storage/store.h"
#include "storage/transaction.h"
#include "storage/validation.h"

namespace comot {
namespace {

// The label counts come from the (platform, label) index; the window count is a column the
// telemetry triggers keep (storage/schema.cc, version 2), so neither grows with the telemetry.
constexpr std::string_view kPlatformColumns =
    "name, description_json, presets_json, created_at, window_count, "
    "(SELECT COUNT(*) FROM behaviours b WHERE b.platform = platforms.name AND b.label = 'random'), "
    "(SELECT COUNT(*) FROM behaviours b WHERE b.platform = platforms.name AND b.label = 'collective'), "
    "(SELECT COUNT(*) FROM behaviours b WHERE b.platform = platforms.name AND b.label = 'unlabelled')";
constexpr std::string_view kBehaviourColumns =
    "id, platform, name, origin, label, ws, wa, wc, vmax, vmin, rs, rc, ra, ps, pc, pa, created_at, window_count";
// Where the 11 parameter columns (ws … pa, in SwarmParams order) start: as a 0-based column of
// kBehaviourColumns, and as a 1-based parameter of the INSERT below.
constexpr int kFirstParamColumn = 5;
constexpr int kFirstParamParameter = 5;

PlatformRecord ReadPlatform(const Statement& row) {
  PlatformRecord platform{row.ColumnText(0), row.ColumnText(1), row.ColumnText(2), row.ColumnInt64(3)};
  platform.window_count = row.ColumnInt64(4);
  platform.behaviours = {static_cast<int>(row.ColumnInt64(5)), static_cast<int>(row.ColumnInt64(6)),
                         static_cast<int>(row.ColumnInt64(7))};
  return platform;
}

BehaviourRecord ReadBehaviour(const Statement& row) {
  BehaviourRecord behaviour;
  behaviour.id = row.ColumnInt64(0);
  behaviour.platform = row.ColumnText(1);
  behaviour.name = row.ColumnText(2);
  behaviour.origin = row.ColumnText(3);
  behaviour.label = row.ColumnText(4);
  for (int i = 0; i < kParamCount; ++i) {
    behaviour.params.values[static_cast<std::size_t>(i)] = row.ColumnDouble(kFirstParamColumn + i);
  }
  behaviour.created_at_ms = row.ColumnInt64(kFirstParamColumn + kParamCount);
  behaviour.window_count = row.ColumnInt64(kFirstParamColumn + kParamCount + 1);
  return behaviour;
}

Result<std::vector<BehaviourRecord>> ReadBehaviours(Statement& query) {
  std::vector<BehaviourRecord> behaviours;
  for (;;) {
    Result<bool> row = query.Step();
    if (!row.ok()) return row.status();
    if (!*row) return behaviours;
    behaviours.push_back(ReadBehaviour(query));
  }
}

Result<std::string> LabelForIntent(const Preset& preset) {
  if (preset.intent.empty()) return std::string("unlabelled");
  if (preset.intent == "random" || preset.intent == "collective") return preset.intent;
  return Status::InvalidArgument("preset '" + preset.name + "': intent '" + preset.intent +
                                 "' must be random, collective or empty");
}

}  // namespace

Result<PlatformRecord> Store::InsertPlatformLocked(PlatformRecord platform) {
  if (Status s = ValidatePlatformName(platform.name); !s.ok()) return s;
  platform.created_at_ms = Now();
  platform.behaviours = {};
  platform.window_count = 0;
  Result<Statement> insert = database_.Prepare(
      "INSERT INTO platforms (name, description_json, presets_json, created_at) VALUES (?, ?, ?, ?)");
  if (!insert.ok()) return insert.status();
  insert->BindAll(platform.name, platform.description_json, platform.presets_json, platform.created_at_ms);
  if (Status s = insert->Run(); !s.ok()) {
    if (s.code() == Status::Code::kAlreadyExists) {
      return Status::AlreadyExists("platform '" + platform.name + "' already exists");
    }
    return s;
  }
  return platform;
}

Result<PlatformRecord> Store::CreatePlatform(PlatformRecord platform) {
  std::lock_guard lock(mutex_);
  return InsertPlatformLocked(std::move(platform));
}

Result<PlatformRecord> Store::GetPlatform(std::string_view name) {
  std::lock_guard lock(mutex_);
  Result<Statement> query =
      database_.Prepare("SELECT " + std::string(kPlatformColumns) + " FROM platforms WHERE name = ?");
  if (!query.ok()) return query.status();
  query->BindAll(name);
  Result<bool> found = query->Step();
  if (!found.ok()) return found.status();
  if (!*found) return Status::NotFound("platform '" + std::string(name) + "' not found");
  return ReadPlatform(*query);
}

Result<std::vector<PlatformRecord>> Store::ListPlatforms() {
  std::lock_guard lock(mutex_);
  Result<Statement> query =
      database_.Prepare("SELECT " + std::string(kPlatformColumns) + " FROM platforms ORDER BY name");
  if (!query.ok()) return query.status();
  std::vector<PlatformRecord> platforms;
  for (;;) {
    Result<bool> row = query->Step();
    if (!row.ok()) return row.status();
    if (!*row) return platforms;
    platforms.push_back(ReadPlatform(*query));
  }
}

Result<BehaviourRecord> Store::InsertBehaviourLocked(BehaviourRecord behaviour) {
  if (Status s = ValidateName("behaviour name", behaviour.name); !s.ok()) return s;
  if (Status s = ValidateOneOf("origin", behaviour.origin, kBehaviourOrigins); !s.ok()) return s;
  if (Status s = ValidateOneOf("label", behaviour.label, kBehaviourLabels); !s.ok()) return s;
  if (Status s = ValidateFiniteParams(behaviour.params); !s.ok()) return s;
  if (Status s = RequirePlatformLocked(behaviour.platform); !s.ok()) return s;
  behaviour.created_at_ms = Now();
  behaviour.window_count = 0;
  Result<Statement> insert = database_.Prepare(
      "INSERT INTO behaviours (platform, name, origin, label, ws, wa, wc, vmax, vmin, rs, rc, ra, ps, pc, pa, "
      "created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!insert.ok()) return insert.status();
  insert->BindAll(behaviour.platform, behaviour.name, behaviour.origin, behaviour.label);
  for (int i = 0; i < kParamCount; ++i) {
    insert->Bind(kFirstParamParameter + i, behaviour.params.values[static_cast<std::size_t>(i)]);
  }
  insert->Bind(kFirstParamParameter + kParamCount, behaviour.created_at_ms);
  if (Status s = insert->Run(); !s.ok()) {
    if (s.code() == Status::Code::kAlreadyExists) {
      return Status::AlreadyExists("behaviour '" + behaviour.name + "' already exists on platform '" +
                                   behaviour.platform + "'");
    }
    return s;
  }
  behaviour.id = database_.LastInsertRowId();
  return behaviour;
}

Result<std::optional<BehaviourRecord>> Store::FindBehaviourByParamsLocked(std::string_view platform,
                                                                          const SwarmParams& params) {
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<Statement> query = database_.Prepare(
      "SELECT " + std::string(kBehaviourColumns) +
      " FROM behaviours WHERE platform = ? AND ws = ? AND wa = ? AND wc = ? AND vmax = ? AND vmin = ? AND rs = ? "
      "AND rc = ? AND ra = ? AND ps = ? AND pc = ? AND pa = ? ORDER BY id LIMIT 1");
  if (!query.ok()) return query.status();
  query->BindAll(platform);
  for (int i = 0; i < kParamCount; ++i) {
    query->Bind(2 + i, params.values[static_cast<std::size_t>(i)]);
  }
  Result<bool> found = query->Step();
  if (!found.ok()) return found.status();
  if (!*found) return std::optional<BehaviourRecord>();
  return std::optional<BehaviourRecord>(ReadBehaviour(*query));
}

Result<BehaviourRecord> Store::AddBehaviour(BehaviourRecord behaviour) {
  std::lock_guard lock(mutex_);
  return InsertBehaviourLocked(std::move(behaviour));
}

Result<BehaviourRecord> Store::GetBehaviour(std::int64_t id) {
  std::lock_guard lock(mutex_);
  return GetBehaviourLocked(id);
}

Result<BehaviourRecord> Store::GetBehaviourLocked(std::int64_t id) {
  Result<Statement> query =
      database_.Prepare("SELECT " + std::string(kBehaviourColumns) + " FROM behaviours WHERE id = ?");
  if (!query.ok()) return query.status();
  query->BindAll(id);
  Result<bool> found = query->Step();
  if (!found.ok()) return found.status();
  if (!*found) return Status::NotFound("behaviour " + std::to_string(id) + " not found");
  return ReadBehaviour(*query);
}

Result<BehaviourRecord> Store::LabelBehaviour(std::int64_t id, std::string_view label) {
  std::lock_guard lock(mutex_);
  return LabelBehaviourLocked(id, label);
}

Result<BehaviourRecord> Store::LabelBehaviourLocked(std::int64_t id, std::string_view label) {
  if (Status s = ValidateOneOf("label", label, kWindowLabels); !s.ok()) return s;
  Result<BehaviourRecord> behaviour = GetBehaviourLocked(id);
  if (!behaviour.ok()) return behaviour.status();
  if (behaviour->label != "unlabelled") {
    return Status::FailedPrecondition("behaviour " + std::to_string(id) + " is already labelled " +
                                      behaviour->label + "; a label once given is not changed");
  }
  Result<Statement> update = database_.Prepare("UPDATE behaviours SET label = ? WHERE id = ?");
  if (!update.ok()) return update.status();
  update->BindAll(label, id);
  if (Status s = update->Run(); !s.ok()) return s;
  behaviour->label = std::string(label);
  return behaviour;
}

Result<std::vector<BehaviourRecord>> Store::ListBehaviours(std::string_view platform) {
  std::lock_guard lock(mutex_);
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<Statement> query = database_.Prepare("SELECT " + std::string(kBehaviourColumns) +
                                              " FROM behaviours WHERE platform = ? ORDER BY id");
  if (!query.ok()) return query.status();
  query->BindAll(platform);
  return ReadBehaviours(*query);
}

Result<std::vector<BehaviourRecord>> Store::ListBehavioursWithWindows(std::string_view platform,
                                                                      std::span<const std::string_view> labels) {
  std::lock_guard lock(mutex_);
  if (labels.empty()) return Status::InvalidArgument("labels must name at least one label");
  for (std::string_view label : labels) {
    if (Status s = ValidateOneOf("label", label, kBehaviourLabels); !s.ok()) return s;
  }
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<Statement> query = database_.Prepare(SelectBehavioursWithWindowsSql(kBehaviourColumns, labels.size()));
  if (!query.ok()) return query.status();
  query->BindAll(platform);
  for (std::size_t k = 0; k < labels.size(); ++k) query->Bind(static_cast<int>(k) + 2, labels[k]);
  return ReadBehaviours(*query);
}

Result<int> Store::SeedPlatforms(const std::vector<SeedPlatform>& seeds) {
  std::lock_guard lock(mutex_);
  int created = 0;
  Status status = InTransaction(database_, [&]() -> Status {
    for (const SeedPlatform& seed : seeds) {
      Status exists = RequirePlatformLocked(seed.name);
      if (exists.ok()) continue;
      if (exists.code() != Status::Code::kNotFound) return exists;
      const std::string where = "seed platform '" + seed.name + "': ";
      Result<PlatformRecord> platform =
          InsertPlatformLocked({seed.name, seed.description_json, seed.presets_json, 0});
      if (!platform.ok()) return WithContext(where, platform.status());
      for (const Preset& preset : seed.presets) {
        if (preset.platform != seed.name) {
          return Status::InvalidArgument(where + "preset '" + preset.name + "' belongs to platform '" +
                                         preset.platform + "'");
        }
        Result<std::string> label = LabelForIntent(preset);
        if (!label.ok()) return WithContext(where, label.status());
        Result<BehaviourRecord> behaviour =
            InsertBehaviourLocked({0, seed.name, preset.name, "preset", *label, preset.params, 0});
        if (!behaviour.ok()) return WithContext(where, behaviour.status());
      }
      ++created;
    }
    return Status::Ok();
  });
  if (!status.ok()) return status;
  return created;
}

}  // namespace comot
