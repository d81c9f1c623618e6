#include "contract/token_file.h"

#include <cctype>
#include <fstream>
#include <sstream>
#include <string_view>

namespace comot::contract {

Result<std::string> ReadTokenFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument("cannot read token file " + path);
  std::ostringstream contents;
  contents << in.rdbuf();
  std::string_view token = contents.view();
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.front()))) token.remove_prefix(1);
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.remove_suffix(1);
  if (token.empty()) return Status::InvalidArgument("token file " + path + " is empty");
  return std::string(token);
}

}  // namespace comot::contract
