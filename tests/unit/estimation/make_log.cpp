// Writes a log of the winding process for the CLI tests: make_log OUT.csv [fault] [noise_scale]
// (fault: a fault input of designs/winding/model.toml, 0.1 from k = 300; noise_scale times the 20 dB sigmas).
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "winding_plant.h"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string fault = argc > 2 ? argv[2] : "";
  const double ns = argc > 3 ? std::atof(argv[3]) : 0.1;
  const auto log = fdi::test::winding_log(fdi::test::step_inputs(501), ns, {fault, 0.0999988, 300}, 11);
  std::ofstream f(argv[1]);
  f.precision(17);
  f << "time";
  for (const auto& n : log.names) f << "," << n;
  f << "\n";
  for (fdi::Index k = 0; k < log.time.size(); ++k) {
    f << log.time(k);
    for (fdi::Index j = 0; j < log.values.cols(); ++j) f << "," << log.values(k, j);
    f << "\n";
  }
  return 0;
}
