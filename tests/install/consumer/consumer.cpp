// Uses the installed toolbox the way a user would: read a model file, design one least-order
// residual generator, check it, and run a design through the runtime's C API.
#include <fdi_runtime.h>

#include <cstdio>
#include <fdi/analysis/hinf_norm.h>
#include <fdi/model/model_file.h>
#include <fdi/synthesis/exact_detection.h>
#include <fdi/synthesis/residual_generator.h>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const fdi::Model model = fdi::Model::load(argv[1]);
  const fdi::StateSpace plant = model.evaluate();
  const fdi::FaultPlant fp = fdi::fault_plant(plant);
  fdi::DetectionOptions opt;
  opt.strong = false;  // every fault, weakly (one scalar residual)
  const fdi::DetectionResult r = fdi::exact_fault_detection(fp, opt);
  if (!fdi::usable(r.status)) {
    std::fprintf(stderr, "consumer: no detector: %s\n", r.message.c_str());
    return 1;
  }
  const double hinf = fdi::hinf_norm(r.generator.Q).value;
  std::printf("consumer: %s, detector of order %ld, ||Q||_inf = %.6g\n", model.name().c_str(),
              static_cast<long>(r.generator.Q.order()), hinf);
  // The runtime rejects a bad design with a message (and links without the engine).
  char err[256];
  fdi_design* d = fdi_design_parse("{}", 2, err, sizeof err);
  if (d != nullptr) return 1;
  std::printf("consumer: runtime rejects an empty design: %s\n", err);
  return 0;
}
