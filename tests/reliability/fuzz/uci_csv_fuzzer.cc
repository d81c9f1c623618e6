// libFuzzer target: a data set in the UCI "Swarm Behaviour" CSV layout as a user hands it to
// `comotctl dataset import FILE --agents N` or `comotctl kb train --train-csv`, through ReadUciCsv.
// The first input byte picks --agents (1–4: a row of the public data set's 200 agents has 2 401
// columns, more than mutation builds; the parser's code is the same for any count); the rest is the
// file. An accepted data set written back with WriteUciCsv must read back identically (the writer
// promises exact floats). Rejections are answers; a crash, a sanitizer report, a leak, a hang or a
// broken round trip is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "engine/recognition/uci_csv.h"
#include "tests/reliability/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int agents = 1 + data[0] % 4;
  std::istringstream file(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  comot::Result<comot::LabelledDataset> read = comot::ReadUciCsv(file, agents);
  if (!read.ok()) return 0;
  std::stringstream written;
  if (comot::Status s = comot::WriteUciCsv(*read, written); !s.ok()) comot::fuzz::Fail("writing failed: " + s.message());
  comot::Result<comot::LabelledDataset> again = comot::ReadUciCsv(written, agents);
  if (!again.ok()) comot::fuzz::Fail("a written data set is refused: " + again.status().message());
  if (again->features != read->features || again->windows.size() != read->windows.size()) {
    comot::fuzz::Fail("a written data set reads back with other values");
  }
  for (size_t w = 0; w < read->windows.size(); ++w) {
    if (again->windows[w].label != read->windows[w].label) comot::fuzz::Fail("window " + std::to_string(w) + " changed its label");
  }
  return 0;
}
