// CSV in the layout of the public UCI "Swarm Behaviour" data set: one row per swarm snapshot,
// agents × the 12 features (x1, y1, xVel1, yVel1, xA1, yA1, xS1, yS1, xC1, yC1, nAC1, nS1, x2, …),
// then a 0/1 class column. A user holding the human-labelled data can train on it instead of ours.
//
// The codec works on streams; opening files is the caller's business.
#pragma once

#include <istream>
#include <ostream>

#include "engine/common/status.h"
#include "engine/recognition/labelled_dataset.h"

namespace comot {

// Writes a header line, then one row per frame of every window (the window's label on each).
Status WriteUciCsv(const LabelledDataset& data, std::ostream& out);

// Reads rows of `agents` × 12 values and a label; an optional header line is recognised by a
// non-numeric first field. Each row becomes a one-frame window without a configuration. Errors name
// the first bad line and column (1-based) and what is wrong there.
Result<LabelledDataset> ReadUciCsv(std::istream& in, int agents = 200);

}  // namespace comot
