// What a fuzz target does when a property it checks breaks: say which, then abort, so libFuzzer
// reports the input as a crash and keeps it. Errors a parser returns are answers, never this.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace comot::fuzz {

[[noreturn]] inline void Fail(const std::string& what) {
  std::fprintf(stderr, "fuzz property broken: %s\n", what.c_str());
  std::abort();
}

}  // namespace comot::fuzz
