// Background jobs (grow, rebuild): their lifecycle and recovery after a crash.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "storage/filtered_reads.h"
#include "storage/store.h"
#include "storage/transaction.h"
#include "storage/validation.h"

namespace comot {
namespace {

constexpr std::string_view kJobColumns =
    "id, kind, platform, state, progress, message, spec_json, result_json, created_at, updated_at";
constexpr std::string_view kNoResultJson = "null";
constexpr std::array<std::string_view, 4> kFinalJobStates = {"succeeded", "failed", "cancelled", "interrupted"};

JobRecord ReadJob(const Statement& row) {
  return {row.ColumnText(0), row.ColumnText(1), row.ColumnText(2), row.ColumnText(3),  row.ColumnDouble(4),
          row.ColumnText(5), row.ColumnText(6), row.ColumnText(7), row.ColumnInt64(8), row.ColumnInt64(9)};
}

bool IsFinal(std::string_view state) {
  return std::find(kFinalJobStates.begin(), kFinalJobStates.end(), state) != kFinalJobStates.end();
}

Status ValidateUpdate(const JobUpdate& update) {
  if (update.state) {
    if (Status s = ValidateOneOf("state", *update.state, kJobStates); !s.ok()) return s;
  }
  if (update.progress && !(std::isfinite(*update.progress) && *update.progress >= 0.0 && *update.progress <= 1.0)) {
    return Status::InvalidArgument("progress must be within [0, 1]");
  }
  return Status::Ok();
}

}  // namespace

Result<JobRecord> Store::GetJobLocked(std::string_view id) {
  Result<Statement> query = database_.Prepare("SELECT " + std::string(kJobColumns) + " FROM jobs WHERE id = ?");
  if (!query.ok()) return query.status();
  query->BindAll(id);
  Result<bool> found = query->Step();
  if (!found.ok()) return found.status();
  if (!*found) return Status::NotFound("job '" + std::string(id) + "' not found");
  return ReadJob(*query);
}

Result<JobRecord> Store::CreateJob(const JobSpec& spec) {
  std::lock_guard lock(mutex_);
  if (!spec.id.empty()) {
    if (Status s = ValidateIdentifier("job id", spec.id); !s.ok()) return s;
  }
  if (Status s = ValidateOneOf("kind", spec.kind, kJobKinds); !s.ok()) return s;
  if (Status s = RequirePlatformLocked(spec.platform); !s.ok()) return s;
  JobRecord job{spec.id, spec.kind, spec.platform, "queued", 0.0, "", spec.spec_json, std::string(kNoResultJson),
                Now(), 0};
  job.updated_at_ms = job.created_at_ms;
  if (job.id.empty()) {
    // 64 random bits from SQLite's generator: collisions are negligible and caught by the primary key.
    Result<std::string> generated = database_.QueryText("SELECT lower(hex(randomblob(8)))");
    if (!generated.ok()) return generated.status();
    job.id = *generated;
  }
  Result<Statement> insert = database_.Prepare("INSERT INTO jobs (" + std::string(kJobColumns) +
                                               ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!insert.ok()) return insert.status();
  insert->BindAll(job.id, job.kind, job.platform, job.state, job.progress, job.message, job.spec_json,
                  job.result_json, job.created_at_ms, job.updated_at_ms);
  if (Status s = insert->Run(); !s.ok()) {
    if (s.code() == Status::Code::kAlreadyExists) return Status::AlreadyExists("job '" + job.id + "' already exists");
    return s;
  }
  return job;
}

Result<JobRecord> Store::UpdateJobLocked(std::string_view id, const JobUpdate& update) {
  if (Status s = ValidateUpdate(update); !s.ok()) return s;
  Result<JobRecord> current = GetJobLocked(id);
  if (!current.ok()) return current.status();
  if (IsFinal(current->state)) {
    return Status::FailedPrecondition("job '" + std::string(id) + "' has already " +
                                      (current->state == "cancelled" ? "been cancelled" : current->state) +
                                      " and can no longer change");
  }
  JobRecord job = std::move(*current);
  if (update.state) job.state = *update.state;
  if (update.progress) job.progress = *update.progress;
  if (update.message) job.message = *update.message;
  if (update.result_json) job.result_json = *update.result_json;
  job.updated_at_ms = Now();
  Result<Statement> write = database_.Prepare(
      "UPDATE jobs SET state = ?, progress = ?, message = ?, result_json = ?, updated_at = ? WHERE id = ?");
  if (!write.ok()) return write.status();
  write->BindAll(job.state, job.progress, job.message, job.result_json, job.updated_at_ms, job.id);
  if (Status s = write->Run(); !s.ok()) return s;
  return job;
}

Result<JobRecord> Store::UpdateJob(std::string_view id, const JobUpdate& update) {
  std::lock_guard lock(mutex_);
  JobRecord job;
  Status status = InTransaction(database_, [&]() -> Status {
    Result<JobRecord> updated = UpdateJobLocked(id, update);
    if (!updated.ok()) return updated.status();
    job = std::move(*updated);
    return Status::Ok();
  });
  if (!status.ok()) return status;
  return job;
}

Result<JobRecord> Store::GetJob(std::string_view id) {
  std::lock_guard lock(mutex_);
  return GetJobLocked(id);
}

Result<std::vector<JobRecord>> Store::ListJobs(std::optional<std::string_view> state) {
  std::lock_guard lock(mutex_);
  if (state) {
    if (Status s = ValidateOneOf("state", *state, kJobStates); !s.ok()) return s;
  }
  Result<Statement> query =
      database_.Prepare(SelectJobsSql(kJobColumns, state ? JobScope::kOneState : JobScope::kAll));
  if (!query.ok()) return query.status();
  if (state) query->BindAll(*state);
  std::vector<JobRecord> jobs;
  for (;;) {
    Result<bool> row = query->Step();
    if (!row.ok()) return row.status();
    if (!*row) return jobs;
    jobs.push_back(ReadJob(*query));
  }
}

Result<int> Store::RecoverInterruptedJobs() {
  std::lock_guard lock(mutex_);
  Result<Statement> recover = database_.Prepare(
      "UPDATE jobs SET state = 'interrupted', message = ?, updated_at = ? WHERE state IN ('queued', 'running') "
      "RETURNING id");
  if (!recover.ok()) return recover.status();
  recover->BindAll(kInterruptedJobMessage, Now());
  int recovered = 0;
  for (;;) {
    Result<bool> row = recover->Step();
    if (!row.ok()) return row.status();
    if (!*row) return recovered;
    ++recovered;
  }
}

}  // namespace comot
