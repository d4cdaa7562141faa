// The bytes of a file as a string (empty when it cannot be read), for the runtime tests.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace fdi::runtime::test {

inline std::string file_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace fdi::runtime::test
