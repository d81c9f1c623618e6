// Feature views: which per-agent features a knowledge base and the temporal transfer see.
//
// kRecognition (default) is rotation- and translation-invariant: speed = |v|, |A|, cos(v, A), |S|,
// |C|, nAC, nS. Raw x, y, vx, vy… depend on where a swarm is and which way it heads, and a robot arena
// shares neither with boids; on the raw 12 a prototype knowledge base could not recognise transferred
// robot behaviours (DESIGN §3.2). kRaw12 is the paper-literal option.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/features/temporal_features.h"

namespace comot {

enum class FeatureView { kRecognition, kRaw12 };

inline constexpr int kRecognitionFeatureCount = 7;

std::string_view ViewName(FeatureView view);  // "recognition" / "raw12"
std::optional<FeatureView> ViewFromName(std::string_view name);
int ViewWidth(FeatureView view);
std::vector<std::string> ViewFeatureNames(FeatureView view);

// Projects one row of the 12 raw features (any arithmetic type) onto the view.
template <typename In, typename Out>
void ProjectRow(FeatureView view, const In* raw, Out* out);

}  // namespace comot

#include "engine/features/feature_view_inl.h"
