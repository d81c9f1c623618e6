// The rows the Store reads and writes, as plain structs. Fields marked "set by the store" are
// ignored on input and filled in on output. JSON-valued fields hold JSON text that the caller
// produced (the server converts protobuf messages to JSON at its edge); the store only checks that
// the text is valid JSON, it never interprets it.
//
// Enumerations are strings ("preset", "collective", …) because they arrive as strings from the
// front ends and leave as strings in JSON; the vocabularies below are the only accepted values.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/platform/swarm_params.h"

namespace comot {

// "sampled": drawn uniformly within the platform's bounds by a growth job, to start it from.
inline constexpr std::array<std::string_view, 4> kBehaviourOrigins = {"preset", "sampled", "tuned", "telemetry"};
inline constexpr std::array<std::string_view, 3> kBehaviourLabels = {"random", "collective", "unlabelled"};
inline constexpr std::array<std::string_view, 2> kWindowLabels = {"random", "collective"};
inline constexpr std::array<std::string_view, 3> kLibraryOrigins = {"rebuild", "grow", "import"};
inline constexpr std::array<std::string_view, 2> kJobKinds = {"grow", "rebuild"};
inline constexpr std::array<std::string_view, 6> kJobStates = {"queued", "running",   "succeeded",
                                                              "failed", "cancelled", "interrupted"};

// A platform's behaviours by label.
struct BehaviourCounts {
  int random = 0;
  int collective = 0;
  int unlabelled = 0;
};

// Times are unix milliseconds throughout.
struct PlatformRecord {
  std::string name;  // [a-z0-9_-]{1,64}
  std::string description_json;
  std::string presets_json;
  std::int64_t created_at_ms = 0;  // set by the store
  BehaviourCounts behaviours{};    // set by the store
  std::int64_t window_count = 0;   // set by the store: telemetry windows stored for the platform
};

struct BehaviourRecord {
  std::int64_t id = 0;  // set by the store
  std::string platform;
  std::string name;    // unique within the platform
  std::string origin;  // kBehaviourOrigins
  std::string label;   // kBehaviourLabels
  SwarmParams params;  // all 11 finite, in the platform's units
  std::int64_t created_at_ms = 0;  // set by the store
  std::int64_t window_count = 0;   // set by the store: telemetry windows filed under the behaviour
};

// One window of robot telemetry as a gateway sent it. `frames_blob` is EncodeFrames' layout
// (storage/frames_codec.h); its size must match robots × frames.
struct TelemetryWindow {
  std::int64_t id = 0;  // set by the store
  std::string platform;
  std::optional<std::int64_t> behaviour_id;  // the behaviour the robots were running, when known
  std::string gateway_id;
  std::int64_t sequence = 0;  // per gateway, ≥ 0; (gateway_id, sequence) identifies a window
  int robots = 0;
  int frames = 0;
  double tick_seconds = 0.0;
  std::optional<std::string> label;  // kWindowLabels; unset for unlabelled windows
  std::vector<std::uint8_t> frames_blob;
  std::int64_t received_at_ms = 0;  // set by the store
};

// What InsertWindow tells a gateway: the window's id, and whether this call stored it or it was
// already there from an earlier attempt (an idempotent retry). Either way the window is acknowledged.
struct WindowAck {
  std::int64_t window_id = 0;
  bool newly_stored = false;
};

// An immutable transfer library: once stored, no field ever changes.
struct LibraryVersionRecord {
  std::string platform;
  int version = 0;                 // set by the store: 1, 2, 3, … per platform
  std::int64_t created_at_ms = 0;  // set by the store
  std::string library_json;        // the library itself, opaque to the store
  std::string mode;                // transfer mode ("paper", "robust")
  std::string view;                // feature view ("recognition", …)
  std::string selection;           // similar-feature selection ("same_name", …)
  std::string source_statistics_id;
  std::string balance;             // class mix of the boid statistics ("class_balanced", …)
  std::string configuration;       // configuration transfer ("grounded", "algorithm1", "bounds")
  double source_structured_share = 0.5;  // [0, 1]
  int random_count = 0;
  int collective_count = 0;
  std::int64_t window_count = 0;  // telemetry windows it was built from (0: built elsewhere)
  double build_seconds = 0.0;
  std::int64_t robot_rows = 0;
  double mean_parameter_kld = 0.0;
  double mean_feature_kld = 0.0;
  std::string origin;                 // kLibraryOrigins
  std::optional<std::string> job_id;  // the job that built it, if any
  std::string note;
};

// One step of iterative library growth; the history is append-only.
struct GrowthRecord {
  std::int64_t id = 0;  // set by the store; orders the history
  std::string platform;
  int iteration = 0;
  int library_version = 0;  // an existing version of the same platform
  int random_count = 0;
  int collective_count = 0;
  std::string metrics_json;
  std::int64_t created_at_ms = 0;  // set by the store
  // How the step's tuned behaviour was judged (schema 3): the label it was stored with; the
  // library-free ground truth's share of collective windows of its run, none when the step did not
  // verify (the paper's loop, and every step before schema 3); the library's own structured fraction
  // of the run, which the loop reports but does not trust; and whether it tuned a uniform draw.
  std::string label = "collective";  // kWindowLabels
  std::optional<double> ground_truth_share = std::nullopt;
  double library_structured_fraction = 0.0;
  bool explored = false;
};

// A job as CreateJob receives it; the store adds state "queued", progress 0 and the times.
struct JobSpec {
  std::string id;  // empty: the store generates 16 hex digits
  std::string kind;  // kJobKinds
  std::string platform;
  std::string spec_json;
};

struct JobRecord {
  std::string id;
  std::string kind;
  std::string platform;
  std::string state;  // kJobStates
  double progress = 0.0;  // [0, 1]
  std::string message;
  std::string spec_json;
  std::string result_json;  // "null" until the job reports a result
  std::int64_t created_at_ms = 0;
  std::int64_t updated_at_ms = 0;
};

// A change to a job; unset fields keep their value. Jobs in a final state (succeeded, failed,
// cancelled) no longer change.
struct JobUpdate {
  std::optional<std::string> state;
  std::optional<double> progress;
  std::optional<std::string> message;
  std::optional<std::string> result_json;
};

// A named artefact the server loaded (knowledge base, policy, source statistics, …), kept so every
// stored result can be traced to the exact artefact by its hash.
struct ArtefactRecord {
  std::string name;
  std::string hash;
  std::string content;
  std::int64_t loaded_at_ms = 0;  // set by the store
};

}  // namespace comot
