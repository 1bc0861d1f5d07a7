#include "base/read_file.h"

#include <fstream>
#include <sstream>

namespace wheelwear::base {

bool ReadFile(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream all;
  all << in.rdbuf();
  *text = all.str();
  return true;
}

}  // namespace wheelwear::base
