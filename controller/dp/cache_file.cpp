#include "dp/cache_file.hpp"

#include <sys/stat.h>

namespace eco::dp {

void makeDirs(const std::string& dir) {
  for (size_t pos = 1; pos <= dir.size(); ++pos) {
    if (pos == dir.size() || dir[pos] == '/') ::mkdir(dir.substr(0, pos).c_str(), 0755);
  }
}

}  // namespace eco::dp
