// A private directory for one comotd under test: its database, the token file it and its clients
// read, and the programs' output. Removed afterwards, unless kept so that a failed run's logs and
// database can be looked at.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace comot::reliability {

class ScratchDirectory {
 public:
  // A fresh directory under the system's temporary one, named after `label` and this process, with
  // the token file (owner-only, as comotd expects of a secret).
  ScratchDirectory(std::string_view label, std::string_view token);
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  ~ScratchDirectory();

  const std::filesystem::path& path() const { return path_; }
  const std::string& token() const { return token_; }
  std::filesystem::path token_file() const { return path_ / "token"; }
  std::filesystem::path db_path() const { return path_ / "var" / "comot.db"; }

  void Keep() { keep_ = true; }

 private:
  std::filesystem::path path_;
  std::string token_;
  bool keep_ = false;
};

}  // namespace comot::reliability
