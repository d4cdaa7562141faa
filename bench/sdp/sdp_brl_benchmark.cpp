// BRL observer family (../shared/reference/brl): fdi::solvers::solve_sdp against CSDP on the same
// problems, in the same run. For each instance <tag> in DIR (written by make_brl.py):
//   1. build the LMI from <tag>.txt with the LmiProblem builder and check that it is the problem of
//      brl_family.py's <tag>.dat-s (same c, F_0, F_i up to 1e-12 relative);
//   2. solve it with solve_sdp (timed) and run `csdp <tag>.dat-s` as a subprocess (timed);
//   3. print  sdp n=<n> variant=<v> ratio_to_csdp=<ours/csdp> rel_diff=<|ours-csdp|/|csdp|>
//      on stdout (one line per instance) and the details (times, iterations, status) on stderr.
// The objective compared is eta = gamma^2 (the SDP objective c'x). Speed is a ratio measured in
// the same run; nothing here asserts a time.
#include <sys/resource.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "fdi/solvers/lmi_problem.h"
#include "fdi/solvers/sdp_barrier.h"
#include "fdi/solvers/sdpa_format.h"

using namespace fdi::solvers;
using Eigen::MatrixXd;

namespace {

struct Instance {
  int n = 0, p = 0, nq = 0, nw = 0;
  double eps = 0;
  MatrixXd A, C, Bw, Dw;
};

MatrixXd read_matrix(std::istream& in, int rows, int cols) {
  MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) in >> M(i, j);
  return M;
}

Instance read_instance(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  Instance d;
  f >> d.n >> d.p >> d.nq >> d.nw >> d.eps;
  d.A = read_matrix(f, d.n, d.n);
  d.C = read_matrix(f, d.p, d.n);
  d.Bw = read_matrix(f, d.n, d.nw);
  d.Dw = read_matrix(f, d.p, d.nw);
  if (!f) throw std::runtime_error("malformed " + path);
  return d;
}

// min eta s.t. [A'P + PA - C'Y' - YC + I, PBw - YDw; *, -eta I] <= 0, P >= eps I.
LmiProblem build(const Instance& d) {
  LmiProblem prob;
  const Var P = prob.add_symmetric(d.n, "P");
  const Var Y = prob.add_matrix(d.n, d.p, "Y");
  const Var eta = prob.add_scalar("eta");
  Lmi brl({d.n, d.nw}, "BRL");
  brl.add_term(0, 0, P, d.A).add_term(0, 0, Y, -d.C).add_constant(0, 0, MatrixXd::Identity(d.n, d.n));
  brl.add_term(0, 1, P, d.Bw).add_term(0, 1, Y, -d.Dw);
  brl.add_scalar_term(1, 1, eta, -MatrixXd::Identity(d.nw, d.nw));
  prob.add_lmi(brl);
  prob.add_lmi(Lmi({d.n}, "P>=epsI").add_congruence(0, P, -1.0), Strictness::nonstrict, d.eps);
  prob.minimize(LinearForm().add(eta, 1.0));
  return prob;
}

// Same problem: c, and every block's F_0 and F_i (as written to SDPA, i.e. with margins).
double compare(const LmiProblem& a, const LmiProblem& b) {
  if (a.num_scalars() != b.num_scalars() || a.lmis().size() != b.lmis().size()) return INFINITY;
  double d = (a.c() - b.c()).norm() / std::max(1.0, a.c().norm());
  for (std::size_t k = 0; k < a.lmis().size(); ++k) {
    const auto Ga = a.coefficients(static_cast<int>(k)), Gb = b.coefficients(static_cast<int>(k));
    if (Ga.rows() != Gb.rows()) return INFINITY;
    d = std::max(d, MatrixXd(Ga - Gb).norm() / std::max(1.0, MatrixXd(Ga).norm()));
    d = std::max(d, (a.lmis()[k].F0 - b.lmis()[k].F0).norm() / std::max(1.0, a.lmis()[k].F0.norm()));
  }
  return d;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of this process (user + system) and of its waited-for children (csdp).
double cpu_self() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double cpu_children() {
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: sdp_brl_benchmark DIR TAG...\n";
    return 2;
  }
  const std::string dir = argv[1];
  const bool verbose = std::getenv("SDP_VERBOSE") != nullptr;
  int bad = 0;
  for (int a = 2; a < argc; ++a) {
    const std::string tag = argv[a];
    const Instance d = read_instance(dir + "/" + tag + ".txt");
    LmiProblem prob = build(d);
    // 1. same problem as brl_family.py's file
    std::ostringstream ours_sdpa;
    write_sdpa(prob, ours_sdpa);
    std::istringstream ours_in(ours_sdpa.str());
    const double same = compare(read_sdpa(ours_in), read_sdpa(dir + "/" + tag + ".dat-s"));
    // 2. solve
    SdpOptions opt;
    opt.verbose = verbose;
    if (const char* v = std::getenv("SDP_DECREASE")) opt.centering_decrease = std::atof(v);
    if (const char* v = std::getenv("SDP_KAPPA")) opt.kappa = std::atof(v);
    if (const char* v = std::getenv("SDP_KAPPA_MAX")) opt.kappa_max = std::atof(v);
    if (const char* v = std::getenv("SDP_EXTRAPOLATE")) opt.extrapolate = std::atoi(v) != 0;
    if (const char* v = std::getenv("SDP_JACOBI")) opt.jacobi_scaling = std::atoi(v) != 0;
    if (const char* pl = std::getenv("SDP_IPOPT_PRINT")) opt.ipopt_print_level = std::atoi(pl);
    if (const char* v = std::getenv("SDP_SHIFT")) opt.shifted_start = std::atoi(v) != 0;
    if (const char* v = std::getenv("SDP_SECOND")) opt.second_order = std::atoi(v) != 0;
    if (const char* v = std::getenv("SDP_PRED_DEC")) opt.predictor_decrement = std::atof(v);
    if (const char* v = std::getenv("SDP_REUSE")) opt.reuse_ipopt = std::atoi(v) != 0;
    if (const char* io = std::getenv("SDP_IPOPT_OPTS")) {  // name=value,name=value (experiments)
      std::stringstream ss(io);
      for (std::string kv; std::getline(ss, kv, ',');)
        if (const auto eq = kv.find('='); eq != std::string::npos) opt.ipopt_options.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    // SDP_REPEAT=k: each solver k times, the minimum time of each (the machine is shared).
    const int repeat = std::getenv("SDP_REPEAT") ? std::max(1, std::atoi(std::getenv("SDP_REPEAT"))) : 1;
    SdpResult r;
    double t_ours = INFINITY, c_ours = INFINITY;
    for (int rep = 0; rep < repeat; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_self();
      r = solve_sdp(prob, opt);
      c_ours = std::min(c_ours, cpu_self() - c0);
      t_ours = std::min(t_ours, seconds_since(t0));
    }
    const std::string sol = dir + "/" + tag + ".csdp.sol", log = dir + "/" + tag + ".csdp.log";
    std::remove(sol.c_str());
    const std::string cmd = "OMP_NUM_THREADS=1 csdp " + dir + "/" + tag + ".dat-s " + sol + " > " + log + " 2>&1";
    int rc = 0;
    double t_csdp = INFINITY, c_csdp = INFINITY;
    for (int rep = 0; rep < repeat; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_children();
      rc = std::system(cmd.c_str());
      c_csdp = std::min(c_csdp, cpu_children() - c0);
      t_csdp = std::min(t_csdp, seconds_since(t0));
    }
    double eta_csdp = NAN;
    {
      std::ifstream f(sol);
      Eigen::VectorXd y(prob.num_scalars());
      bool ok = static_cast<bool>(f);
      for (Eigen::Index i = 0; ok && i < y.size(); ++i) ok = static_cast<bool>(f >> y(i));
      if (ok) eta_csdp = prob.c().dot(y);
    }
    const double rel = std::abs(r.objective - eta_csdp) / std::abs(eta_csdp);
    const char* variant = d.eps > 0 ? "PgeI" : "plain";
    std::printf("sdp n=%d variant=%s ratio_to_csdp=%.3f rel_diff=%.2e\n", d.n, variant, c_ours / c_csdp, rel);
    std::fprintf(stderr,
                 "  detail n=%d variant=%s ours_cpu=%.3f csdp_cpu=%.3f ours_wall=%.3f csdp_wall=%.3f wall_ratio=%.3f "
                 "eta=%.10g eta_csdp=%.10g status=%s newton=%d "
                 "outer=%d phase1=%d gap=%.1e min_eig=[%.2e,%.2e] same_problem=%.1e csdp_rc=%d\n",
                 d.n, variant, c_ours, c_csdp, t_ours, t_csdp, t_ours / t_csdp, r.objective, eta_csdp,
                 to_string(r.status), r.ipopt_iterations,
                 r.outer_iterations, r.phase1_iterations, r.gap_bound, r.lmi_min_eig[0], r.lmi_min_eig[1], same, rc);
    std::fflush(stdout);
    if (r.status != SdpStatus::solved || !(same < 1e-12)) ++bad;
  }
  return bad == 0 ? 0 : 1;
}
