#include "tests/reliability/harness/scratch_directory.h"

#include <unistd.h>

#include <atomic>
#include <fstream>

namespace comot::reliability {

ScratchDirectory::ScratchDirectory(std::string_view label, std::string_view token) : token_(token) {
  static std::atomic<int> made{0};
  path_ = std::filesystem::temp_directory_path() /
          ("comot_" + std::string(label) + "_" + std::to_string(::getpid()) + "_" + std::to_string(made++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_ / "var");
  std::ofstream(token_file()) << token << "\n";
  std::filesystem::permissions(token_file(), std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
}

ScratchDirectory::~ScratchDirectory() {
  if (keep_) return;
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace comot::reliability
