// Feature views: which per-agent features a knowledge base and the temporal transfer see.
//
// kRecognition (default): 11 rotation- and translation-invariant features derived from the 12 —
//   speed = |v|, |A|, cos(v, A), |S|, |C|, nAC, nS          (the 7 of DESIGN §3.2)
//   |A|/speed, nS/nAC, cos(v, C), cos(v, S)                  (dimensionless additions)
// Raw x, y, vx, vy… depend on where a swarm is and which way it heads, and a robot arena shares
// neither with boids; on the raw 12 a prototype knowledge base could not recognise transferred robot
// behaviours (DESIGN §3.2). The four additions are free of units and radius scale; they lifted the
// held-out per-window accuracy of the 73-rule knowledge base under the local rater from 0.92 to
// 0.95 (README, "Knowledge base"). cos(v, C) — is the agent heading into its group? — matters most.
// kRecognition7 is exactly DESIGN's 7-feature view; kRaw12 is the paper-literal option.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/features/temporal_features.h"

namespace comot {

enum class FeatureView { kRecognition, kRecognition7, kRaw12 };

inline constexpr int kRecognitionFeatureCount = 11;
inline constexpr int kMaxViewWidth = 12;

std::string_view ViewName(FeatureView view);  // "recognition" / "recognition7" / "raw12"
std::optional<FeatureView> ViewFromName(std::string_view name);
int ViewWidth(FeatureView view);
std::vector<std::string> ViewFeatureNames(FeatureView view);

// Projects one row of the 12 raw features (any arithmetic type) onto the view; `out` has room for
// ViewWidth(view) values.
template <typename In, typename Out>
void ProjectRow(FeatureView view, const In* raw, Out* out);

}  // namespace comot

#include "engine/features/feature_view_inl.h"
