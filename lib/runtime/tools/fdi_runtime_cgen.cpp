// fdi_runtime_cgen DESIGN.json SYMBOL OUT.c: writes a design as C source (c_source.h), for
// targets without a file system: SYMBOL() for the residual generators and observers, SYMBOL_arr()
// for an "arr" section. Exit 0 on success, 2 on a bad design or arguments.
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>

#include "fdi/runtime/c_source.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: fdi_runtime_cgen DESIGN.json SYMBOL OUT.c\n";
    return 2;
  }
  try {
    const std::string src = fdi::runtime::load_c_source(argv[1], argv[2]);
    const std::string out = argv[3], tmp = out + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary);
      f << src;
      if (!f) throw std::runtime_error(out + ": cannot write");
    }
    if (std::rename(tmp.c_str(), out.c_str()) != 0) throw std::runtime_error(out + ": cannot rename");
  } catch (const std::exception& e) {
    std::cerr << "fdi_runtime_cgen: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
