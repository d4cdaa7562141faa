// BRL observer family (bench/sdp/brl_family.py): fdi::solvers::solve_sdp against CSDP, SDPA and
// DSDP on the same problems, in the same run. For each instance <tag> in DIR (written by make_brl.py):
//   1. build the LMI from <tag>.txt with the LmiProblem builder and check that it is the problem of
//      brl_family.py's <tag>.dat-s (same c, F_0, F_i up to 1e-12 relative);
//   2. solve it with solve_sdp (timed) and run `csdp <tag>.dat-s`, `sdpa -ds <tag>.dat-s` (the
//      parameter file kSdpaParam below: eps 1e-8, 16 digits) and `dsdp5 <tag>.dat-s
//      -gaptol 1e-8` as subprocesses (timed: CPU time of the child);
//   3. print  sdp n=<n> variant=<v> ratio_to_csdp=<ours/csdp> rel_diff=<|ours-csdp|/|csdp|>
//      on stdout (one line per instance, the contract line), then
//      sdp_peers n=<n> variant=<v> ratio_to_sdpa=<ours/sdpa> rel_diff_sdpa=<|ours-sdpa|/|sdpa|>
//      ratio_to_dsdp=<ours/dsdp> rel_diff_dsdp=<...> (a peer that is not installed or selected is
//      printed as `skipped` and named on stderr), then
//      sdp_limit n=<n> variant=<v> flop_limit_s=.. ours_cpu=.. fraction_of_limit=.. kkt_factorizations=..
//      predictor_factorizations=.. newton=.. kkt_gflops=.. (the flop model, see below), and
//      the details (times, iterations, status, where our time went: SdpProfile) on stderr.
// SDP_PEERS=sdpa,dsdp (default) selects the further peers; CSDP always runs (the contract line).
// SDP_REDUCED=1: also the problem with Y eliminated (build_reduced), line sdp_reduced.
// SDP_FULL=0 (with SDP_REDUCED=1): the full form is not solved. SDP_CSDP_REF=<tag>=<cpu s>:<eta>,...:
// CSDP is not run on <tag>; its stored CPU time and optimum are the reference (n = 80: minutes of CPU).
// SDP_RED_ETA0: the reduced form's phase-I start eta (default 1, see reduced_start; 0: x = 0).
// SDP_BLAS=reference|openblas-serial|openblas-pthread (run.sh sets it with LD_LIBRARY_PATH): stated in
// the sdp_env line with the BLAS each peer resolves; exit 2 when this process did not map that BLAS.
// The objective compared is eta = gamma^2 (the SDP objective c'x). Speed is a ratio measured in
// the same run; nothing here asserts a time.
#include <sys/resource.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <Eigen/Eigenvalues>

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

// The same problem with the gain Y eliminated (projection lemma; issue 16): with R = Dw Dw' > 0 and
// eta > 0, the BRL block is <= 0 for some Y iff (Schur complement on -eta I, then the square in Y
// completed) A~'P + P A~ + I - eta C'R^-1 C + P B~ B~' P / eta <= 0, i.e.
//     [ A~'P + P A~ + I - eta C'R^-1 C   P B~ ]
//     [ B~'P                           -eta I ]  <= 0,   P >= eps I,
// A~ = A - Bw Dw' R^-1 C, B~ an orthonormal-column factor of the projector I - Dw'R^-1 Dw applied
// to Bw (B~ B~' = Bw (I - Dw'R^-1 Dw) Bw'; for brl_family B~ = B1), with the minimiser
//     Y* = (eta C' + P Bw Dw') R^-1
// in closed form. m = n (n + 1) / 2 + 1 unknowns instead of n (n + 1) / 2 + n p + 1.
struct Reduced {
  LmiProblem prob;
  Var P, eta;
  MatrixXd Rinv;
};
Reduced build_reduced(const Instance& d) {
  Reduced red;
  red.Rinv = (d.Dw * d.Dw.transpose()).inverse();
  const MatrixXd At = d.A - d.Bw * d.Dw.transpose() * red.Rinv * d.C;
  const MatrixXd Pi = MatrixXd::Identity(d.nw, d.nw) - d.Dw.transpose() * red.Rinv * d.Dw;
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(Pi);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < d.nw; ++i)
    if (es.eigenvalues()(i) > 0.5) keep.push_back(i);  // a projector: eigenvalues 0 or 1
  MatrixXd U(d.nw, static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) U.col(static_cast<Eigen::Index>(k)) = es.eigenvectors().col(keep[k]);
  const MatrixXd Bt = d.Bw * U;
  LmiProblem& prob = red.prob;
  red.P = prob.add_symmetric(d.n, "P");
  red.eta = prob.add_scalar("eta");
  Lmi brl({d.n, static_cast<Eigen::Index>(Bt.cols())}, "BRL reduced");
  brl.add_term(0, 0, red.P, At).add_constant(0, 0, MatrixXd::Identity(d.n, d.n));
  brl.add_scalar_term(0, 0, red.eta, -d.C.transpose() * red.Rinv * d.C);
  brl.add_term(0, 1, red.P, Bt);
  brl.add_scalar_term(1, 1, red.eta, -MatrixXd::Identity(Bt.cols(), Bt.cols()));
  prob.add_lmi(brl);
  prob.add_lmi(Lmi({d.n}, "P>=epsI").add_congruence(0, red.P, -1.0), Strictness::nonstrict, d.eps);
  prob.minimize(LinearForm().add(red.eta, 1.0));
  return red;
}

// Phase I's start for the reduced form: P = 0 and eta = eta0 (SDP_RED_ETA0; 0: from x = 0 as the full
// form). In the reduced LMI only -eta C'R^-1 C makes the (1,1) block negative on the range of C', and
// from eta = 0 the phase-I path raises eta by a factor 1.5-2 per centering (it sits in P B~B~'P / eta,
// the Schur complement of the -eta I block): n = 20 / 40 plain spent 26 / 16 of 46 / 38 Newton steps
// in phase I, and n = 80 plain stalled there (t = -0.90 at mu = 2e-3, eta ~ 0.4, a 40-step centering
// without a centre, with the box 100 or 1e4). From eta0 = 1 (the objective's scale, not its optimum)
// phase I takes 3 steps at n = 20 and 40 (the full form's gain Y does the same work linearly from Y = 0).
constexpr double kReducedEta0 = 1.0;
Eigen::VectorXd reduced_start(const Reduced& red, double eta0) {
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(red.prob.num_scalars());
  x0(red.prob.index(red.eta, 0)) = eta0;
  return x0;
}

// The full problem's unknowns from the reduced solution: P and eta as they are, Y = Y*.
Eigen::VectorXd recover_full(const Instance& d, const Reduced& red, const LmiProblem& full, const Eigen::VectorXd& xr) {
  const MatrixXd P = red.prob.value(red.P, xr);
  const double eta = xr(red.prob.index(red.eta, 0));
  const MatrixXd Y = (eta * d.C.transpose() + P * d.Bw * d.Dw.transpose()) * red.Rinv;
  Eigen::VectorXd x(full.num_scalars());
  const auto& vars = full.variables();  // P, Y, eta (build)
  for (Eigen::Index j = 0; j < d.n; ++j)
    for (Eigen::Index i = 0; i <= j; ++i) x(full.index(vars[0], i, j)) = P(i, j);
  for (Eigen::Index k = 0; k < d.p; ++k)
    for (Eigen::Index i = 0; i < d.n; ++i) x(full.index(vars[1], i, k)) = Y(i, k);
  x(full.index(vars[2], 0)) = eta;
  return x;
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
double cpu_children();

// A peer solver run on the instance's SDPA file: CPU time (minimum over the repeats), its eta = c'x
// read from its solution, and its own status line.
struct PeerRun {
  bool ran = false;
  double cpu = INFINITY, wall = INFINITY, eta = NAN;
  int rc = 0;
  std::string status;
};

bool on_path(const std::string& exe) {
  return std::system(("command -v " + exe + " > /dev/null 2>&1").c_str()) == 0;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The first line of `text` that contains `key`, trimmed (empty if none).
std::string line_with(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  if (at == std::string::npos) return "";
  const auto b = text.rfind('\n', at), e = text.find('\n', at);
  std::string l = text.substr(b == std::string::npos ? 0 : b + 1, e == std::string::npos ? std::string::npos : e - b - 1);
  while (!l.empty() && (l.back() == ' ' || l.back() == '\r')) l.pop_back();
  return l;
}

// x from whitespace/comma-separated numbers (CSDP's and DSDP's first solution line, SDPA's xVec).
double eta_from(const std::string& numbers, const Eigen::VectorXd& c) {
  std::string t = numbers;
  for (char& ch : t)
    if (ch == ',' || ch == '{' || ch == '}') ch = ' ';
  std::istringstream in(t);
  Eigen::VectorXd y(c.size());
  for (Eigen::Index i = 0; i < y.size(); ++i)
    if (!(in >> y(i))) return NAN;
  return c.dot(y);
}

PeerRun run_peer(const std::string& cmd, int repeat) {
  PeerRun p;
  p.ran = true;
  for (int rep = 0; rep < repeat; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_children();
    p.rc = std::system(cmd.c_str());
    p.cpu = std::min(p.cpu, cpu_children() - c0);
    p.wall = std::min(p.wall, seconds_since(t0));
  }
  return p;
}

// SDPA's parameters for this benchmark (its default eps 1e-7 and %+8.3e
// printing stop it near 1e-4 on this family).
const char* kSdpaParam =
    "200\tunsigned int maxIteration;\n"
    "1.0E-8\tdouble 0.0 < epsilonStar;\n"
    "1.0E2\tdouble 0.0 < lambdaStar;\n"
    "2.0\tdouble 1.0 < omegaStar;\n"
    "-1.0E7\tdouble lowerBound;\n"
    "1.0E7\tdouble upperBound;\n"
    "0.1\tdouble 0.0 <= betaStar < 1.0;\n"
    "0.2\tdouble 0.0 <= betaBar < 1.0, betaStar <= betaBar;\n"
    "0.9\tdouble 0.0 < gammaStar < 1.0;\n"
    "1.0E-8\tdouble 0.0 < epsilonDash;\n"
    "%+.16e\tchar* xPrint (default %+8.3e, NOPRINT skips printout)\n"
    "%+.16e\tchar* XPrint (default %+8.3e, NOPRINT skips printout)\n"
    "%+.16e\tchar* YPrint (default %+8.3e, NOPRINT skips printout)\n"
    "%+.16e\tchar* infPrint (default %+10.16e, NOPRINT skips printout)\n";

PeerRun run_sdpa(const std::string& dir, const std::string& tag, const Eigen::VectorXd& c, int repeat) {
  const std::string param = dir + "/param.sdpa", out = dir + "/" + tag + ".sdpa.out";
  std::ofstream(param) << kSdpaParam;
  std::remove(out.c_str());
  PeerRun p = run_peer("OMP_NUM_THREADS=1 sdpa -ds " + dir + "/" + tag + ".dat-s -o " + out + " -p " + param +
                           " -numThreads 1 > " + dir + "/" + tag + ".sdpa.log 2>&1",
                       repeat);
  const std::string txt = slurp(out);
  p.status = line_with(txt, "phase.value");
  const auto at = txt.find("xVec");
  if (at != std::string::npos) {
    const auto b = txt.find('{', at), e = txt.find('}', at);
    if (b != std::string::npos && e != std::string::npos) p.eta = eta_from(txt.substr(b, e - b + 1), c);
  }
  return p;
}

PeerRun run_dsdp(const std::string& dir, const std::string& tag, const Eigen::VectorXd& c, int repeat) {
  const std::string sol = dir + "/" + tag + ".dsdp.sol", log = dir + "/" + tag + ".dsdp.log";
  std::remove(sol.c_str());
  // In DIR: dsdp5 appends a summary to results-dsdp-5.8 in its working directory.
  PeerRun p = run_peer("cd " + dir + " && OMP_NUM_THREADS=1 dsdp5 " + tag + ".dat-s -save " + sol + " -gaptol 1e-8 > " +
                           log + " 2>&1",
                       repeat);
  const std::string txt = slurp(log);
  p.status = line_with(txt, "DSDP Terminated");
  if (p.status.empty()) p.status = line_with(txt, "DSDP Converged");
  std::ifstream f(sol);
  std::string first;
  if (std::getline(f, first)) p.eta = eta_from(first, c);
  return p;
}

double cpu_children() {
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// The BLAS and LAPACK libraries this process mapped (reference or OpenBLAS: the ratios compare
// equal BLAS only when CSDP's is the same), from /proc/self/maps.
std::string mapped_blas() {
  std::ifstream maps("/proc/self/maps");
  std::string line, found;
  while (std::getline(maps, line)) {
    const auto at = line.find('/');
    if (at == std::string::npos) continue;
    const std::string path = line.substr(at);
    if ((path.find("blas") != std::string::npos || path.find("lapack") != std::string::npos) &&
        found.find(path) == std::string::npos)
      found += (found.empty() ? "" : ",") + path;
  }
  return found.empty() ? "none" : found;
}

// The libblas.so.3 a peer binary resolves under this process's environment (LD_LIBRARY_PATH, as
// SDP_BLAS in run.sh sets it), from ldd; "static" when it links none (Debian's sdpa carries its own).
std::string resolved_blas(const std::string& exe) {
  FILE* p = popen(("ldd \"$(command -v " + exe + ")\" 2>/dev/null").c_str(), "r");
  if (p == nullptr) return "unknown";
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  pclose(p);
  const auto at = out.find("libblas.so.3 => ");
  if (at == std::string::npos) return "static";
  const auto from = at + 16, to = out.find_first_of(" \n", from);
  std::error_code ec;
  const auto real = std::filesystem::canonical(out.substr(from, to - from), ec);
  return ec ? out.substr(from, to - from) : real.string();
}

// SDP_CSDP_REF=<tag>=<cpu s>:<eta>[,<tag>=...]: CSDP's CPU time and optimum on <tag> from a stored
// run instead of a new one (false when the variable does not name the tag).
bool stored_csdp(const std::string& tag, double& cpu, double& eta) {
  const char* env = std::getenv("SDP_CSDP_REF");
  if (env == nullptr) return false;
  std::stringstream ss(env);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto eq = item.find('='), colon = item.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq || item.substr(0, eq) != tag) continue;
    cpu = std::atof(item.substr(eq + 1, colon - eq - 1).c_str());
    eta = std::atof(item.substr(colon + 1).c_str());
    if (!(cpu > 0) || !std::isfinite(eta)) throw std::runtime_error("SDP_CSDP_REF: bad entry '" + item + "'");
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: sdp_brl_benchmark DIR TAG...\n";
    return 2;
  }
  const std::string dir = std::filesystem::absolute(argv[1]).string();  // dsdp5 runs in it
  const bool verbose = std::getenv("SDP_VERBOSE") != nullptr;
  // Further peers: selected by SDP_PEERS (default both), skipped with a message when not installed.
  const std::string peers = std::getenv("SDP_PEERS") ? std::getenv("SDP_PEERS") : "sdpa,dsdp";
  auto peer_enabled = [&](const char* name, const char* exe, const char* package) {
    if (peers.find(name) == std::string::npos) {
      std::fprintf(stderr, "peer %s skipped: not in SDP_PEERS=%s\n", name, peers.c_str());
      return false;
    }
    if (!on_path(exe)) {
      std::fprintf(stderr, "peer %s skipped: %s is not on PATH (Debian package %s, installed by scripts/install_deps.sh --peers)\n",
                   name, exe, package);
      return false;
    }
    return true;
  };
  const bool use_sdpa = peer_enabled("sdpa", "sdpa", "sdpa");
  const bool use_dsdp = peer_enabled("dsdp", "dsdp5", "dsdp");
  if (!on_path("csdp")) {
    std::fprintf(stderr, "csdp is not on PATH (Debian package coinor-csdp, scripts/install_deps.sh --peers): no ratio_to_csdp\n");
    return 2;
  }
  const char* ls = std::getenv("SDP_LINEAR_SOLVER");
  // SDP_BLAS (set by run.sh with LD_LIBRARY_PATH): the BLAS every solver of the run uses; checked
  // against what this process mapped, so a mislabelled run stops before timing anything.
  const std::string blas = mapped_blas();
  const char* want = std::getenv("SDP_BLAS");
  const std::string want_dir = want == nullptr                            ? ""
                               : std::string(want) == "reference"         ? "/blas/"
                               : std::string(want) == "openblas-serial"   ? "/openblas-serial/"
                               : std::string(want) == "openblas-pthread"  ? "/openblas-pthread/"
                                                                          : "?";
  if (want_dir == "?" || (!want_dir.empty() && blas.find(want_dir) == std::string::npos)) {
    std::fprintf(stderr, "sdp_brl_benchmark: SDP_BLAS=%s: %s (mapped: %s)\n", want,
                 want_dir == "?" ? "not one of reference, openblas-serial, openblas-pthread"
                                 : "this process did not map that library (run it through bench/sdp/run.sh)",
                 blas.c_str());
    return 2;
  }
  const char* threads = std::getenv("OPENBLAS_NUM_THREADS");
  std::fprintf(stderr, "sdp_env blas=%s linear_solver=%s sdp_blas=%s openblas_threads=%s csdp_blas=%s dsdp_blas=%s sdpa_blas=%s\n",
               blas.c_str(), ls != nullptr && std::string(ls) == "mumps" ? "mumps" : "dense",
               want != nullptr ? want : "system-default", threads != nullptr ? threads : "unset",
               resolved_blas("csdp").c_str(), use_dsdp ? resolved_blas("dsdp5").c_str() : "-",
               use_sdpa ? resolved_blas("sdpa").c_str() : "-");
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
    if (const char* v = std::getenv("SDP_KKT_CHOLESKY")) opt.kkt_cholesky = std::atoi(v) != 0;
    if (const char* v = std::getenv("SDP_PHASE1_BOX")) opt.phase1_box = std::atof(v);
    if (const char* v = std::getenv("SDP_LINEAR_SOLVER"))  // dense (default) | mumps
      opt.linear_solver = std::string(v) == "mumps" ? SdpLinearSolver::mumps : SdpLinearSolver::dense;
    if (const char* io = std::getenv("SDP_IPOPT_OPTS")) {  // name=value,name=value (experiments)
      std::stringstream ss(io);
      for (std::string kv; std::getline(ss, kv, ',');)
        if (const auto eq = kv.find('='); eq != std::string::npos) opt.ipopt_options.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    // SDP_REPEAT=k: each solver k times, the minimum time of each (the machine is shared).
    const int repeat = std::getenv("SDP_REPEAT") ? std::max(1, std::atoi(std::getenv("SDP_REPEAT"))) : 1;
    // SDP_FULL=0 (with SDP_REDUCED=1): the full form is not solved and its lines are not printed.
    const bool with_reduced = std::getenv("SDP_REDUCED") != nullptr && std::atoi(std::getenv("SDP_REDUCED")) != 0;
    const bool with_full = !(with_reduced && std::getenv("SDP_FULL") != nullptr && std::atoi(std::getenv("SDP_FULL")) == 0);
    const char* variant = d.eps > 0 ? "PgeI" : "plain";
    const double order = 0.5 * d.n * d.n, t_limit = 30.0 * order * order * order / 3.0 / 1e10;
    // CSDP on brl_family's file, or (SDP_CSDP_REF=<tag>=<cpu s>:<eta>,...) a stored measurement of it
    // on that instance: n = 80 costs CSDP minutes of CPU, which a shared machine need not spend twice.
    double t_csdp = INFINITY, c_csdp = INFINITY, eta_csdp = NAN;
    int rc = 0;
    if (stored_csdp(tag, c_csdp, eta_csdp)) {
      std::fprintf(stderr, "  csdp n=%d: not run, stored measurement cpu=%.4g s eta=%.10g (SDP_CSDP_REF)\n", d.n, c_csdp, eta_csdp);
    } else {
      const std::string sol = dir + "/" + tag + ".csdp.sol", log = dir + "/" + tag + ".csdp.log";
      std::remove(sol.c_str());
      const std::string cmd = "OMP_NUM_THREADS=1 csdp " + dir + "/" + tag + ".dat-s " + sol + " > " + log + " 2>&1";
      for (int rep = 0; rep < repeat; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_children();
        rc = std::system(cmd.c_str());
        c_csdp = std::min(c_csdp, cpu_children() - c0);
        t_csdp = std::min(t_csdp, seconds_since(t0));
      }
      {
        std::ifstream f(sol);
        Eigen::VectorXd y(prob.num_scalars());
        bool ok = static_cast<bool>(f);
        for (Eigen::Index i = 0; ok && i < y.size(); ++i) ok = static_cast<bool>(f >> y(i));
        if (ok) eta_csdp = prob.c().dot(y);
      }
    }
    SdpResult r;
    double t_ours = NAN, c_ours = NAN;
    if (with_full) {
      t_ours = c_ours = INFINITY;
      for (int rep = 0; rep < repeat; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_self();
        SdpResult rr = solve_sdp(prob, opt);
        const double c1 = cpu_self() - c0;
        if (c1 < c_ours) r = std::move(rr);  // the details and profile of the fastest repeat
        c_ours = std::min(c_ours, c1);
        t_ours = std::min(t_ours, seconds_since(t0));
      }
      const double rel = std::abs(r.objective - eta_csdp) / std::abs(eta_csdp);
      std::printf("sdp n=%d variant=%s ratio_to_csdp=%.3f rel_diff=%.2e\n", d.n, variant, c_ours / c_csdp, rel);
      std::fflush(stdout);
      PeerRun sdpa, dsdp;
      if (use_sdpa) sdpa = run_sdpa(dir, tag, prob.c(), repeat);
      if (use_dsdp) dsdp = run_dsdp(dir, tag, prob.c(), repeat);
      auto col = [&](const PeerRun& pr, const char* name) {
        if (!pr.ran) return std::string(" ratio_to_") + name + "=skipped rel_diff_" + name + "=skipped";
        char buf[160];
        std::snprintf(buf, sizeof buf, " ratio_to_%s=%.3f rel_diff_%s=%.2e", name, c_ours / pr.cpu, name,
                      std::abs(r.objective - pr.eta) / std::abs(pr.eta));
        return std::string(buf);
      };
      std::printf("sdp_peers n=%d variant=%s%s%s\n", d.n, variant, col(sdpa, "sdpa").c_str(), col(dsdp, "dsdp").c_str());
      for (const auto* pr : {&sdpa, &dsdp}) {
        if (!pr->ran) continue;
        std::fprintf(stderr, "  peer %s n=%d variant=%s cpu=%.3f wall=%.3f eta=%.10g rc=%d status='%s'\n",
                     pr == &sdpa ? "sdpa" : "dsdp", d.n, variant, pr->cpu, pr->wall, pr->eta, pr->rc, pr->status.c_str());
      }
      const SdpProfile& pf = r.profile;
      std::fprintf(stderr,
                   "  profile n=%d variant=%s total=%.4f setup=%.4f ipopt=%.4f (evaluate=%.4f gradient=%.4f hessian=%.4f "
                   "ipopt_own=%.4f) path=%.4f phase1=%.4f verify=%.4f ipopt_calls=%d evaluations=%d hessians=%d predictor_points=%d "
                   "kkt_factorizations=%d (%.4f s, %.2f GFLOP/s) kkt_shifted=%d kkt_floored_pivots=%d kkt_hint_fallbacks=%d kkt_solve=%.4f "
                   "predictor_factorizations=%d\n",
                   d.n, variant, r.seconds, pf.setup, pf.ipopt, pf.evaluate, pf.gradient, pf.hessian,
                   pf.ipopt - pf.evaluate - pf.gradient - pf.hessian, pf.predictor, pf.phase1, pf.verify, pf.ipopt_calls,
                   pf.evaluations, pf.hessians, pf.predictor_points, pf.kkt_factorizations,
                   pf.kkt_factor, pf.kkt_factor > 0 ? 1e-9 * pf.kkt_flops / pf.kkt_factor : 0.0, pf.kkt_shifted, pf.kkt_floored_pivots, pf.kkt_hint_fallbacks,
                   pf.kkt_solve, pf.predictor_factorizations);
      std::fprintf(stderr,
                   "  detail n=%d variant=%s ours_cpu=%.3f csdp_cpu=%.3f ours_wall=%.3f csdp_wall=%.3f wall_ratio=%.3f "
                   "eta=%.10g eta_csdp=%.10g status=%s newton=%d "
                   "outer=%d phase1=%d gap=%.1e min_eig=[%.2e,%.2e] same_problem=%.1e csdp_rc=%d\n",
                   d.n, variant, c_ours, c_csdp, t_ours, t_csdp, t_ours / t_csdp, r.objective, eta_csdp,
                   to_string(r.status), r.ipopt_iterations,
                   r.outer_iterations, r.phase1_iterations, r.gap_bound, r.lmi_min_eig[0], r.lmi_min_eig[1], same, rc);
      // Against the flop limit of this family: 30 dense Cholesky factorisations of order
      // n^2 / 2 at 10 GFLOP/s (0.51 s at n = 40, 33 s at n = 80, 35 min at n = 160); fraction =
      // limit / our CPU time (1: at the limit).
      std::printf("sdp_limit n=%d variant=%s flop_limit_s=%.4g ours_cpu=%.4g fraction_of_limit=%.3f kkt_factorizations=%d "
                  "predictor_factorizations=%d newton=%d kkt_gflops=%.2f\n",
                  d.n, variant, t_limit, c_ours, t_limit / c_ours, pf.kkt_factorizations, pf.predictor_factorizations,
                  r.ipopt_iterations, pf.kkt_factor > 0 ? 1e-9 * pf.kkt_flops / pf.kkt_factor : 0.0);
      std::fflush(stdout);
      if (r.status != SdpStatus::solved || !(same < 1e-12)) ++bad;
    }
    // SDP_REDUCED=1: also the projection-lemma form (build_reduced), timed the same way; its Y* is
    // checked on the full problem (lambda_max of each full block at (P, Y*, eta), <= 0 up to roundoff).
    if (with_reduced) {
      const Reduced red = build_reduced(d);
      SdpOptions ropt = opt;
      const double eta0 = std::getenv("SDP_RED_ETA0") ? std::atof(std::getenv("SDP_RED_ETA0")) : kReducedEta0;
      if (eta0 > 0) ropt.x0 = reduced_start(red, eta0);
      SdpResult rr;
      double c_red = INFINITY;
      for (int rep = 0; rep < repeat; ++rep) {
        const double c0 = cpu_self();
        SdpResult x = solve_sdp(red.prob, ropt);
        const double c1 = cpu_self() - c0;
        if (c1 < c_red) rr = std::move(x);
        c_red = std::min(c_red, c1);
      }
      const Eigen::VectorXd xf = recover_full(d, red, prob, rr.x);
      double worst = -INFINITY;  // max over the full blocks of lambda_max(F_b) + margin_b, relative to ||F_b||
      for (int b = 0; b < 2; ++b) {
        const MatrixXd F = prob.evaluate(b, xf);
        const double lmax = Eigen::SelfAdjointEigenSolver<MatrixXd>(F, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
        worst = std::max(worst, (lmax + prob.lmis()[b].margin) / std::max(1.0, F.norm()));
      }
      const double eta_full = prob.c().dot(xf);
      const SdpProfile& pq = rr.profile;
      std::printf("sdp_reduced n=%d variant=%s m=%ld (full %ld) ratio_to_csdp=%.3f ratio_to_full=%.3f rel_diff=%.2e "
                  "newton=%d (full %d) kkt_factorizations=%d predictor_factorizations=%d fraction_of_limit=%.3f "
                  "status=%s full_lmi_max_eig_rel=%.1e\n",
                  d.n, variant, static_cast<long>(red.prob.num_scalars()), static_cast<long>(prob.num_scalars()),
                  c_red / c_csdp, c_red / c_ours, std::abs(eta_full - eta_csdp) / std::abs(eta_csdp), rr.ipopt_iterations,
                  r.ipopt_iterations, pq.kkt_factorizations, pq.predictor_factorizations, t_limit / c_red,
                  to_string(rr.status), worst);
      std::fprintf(stderr,
                   "  reduced n=%d variant=%s cpu=%.3f eta=%.10g min_eig=[%.2e,%.2e] outer=%d phase1=%d ipopt_calls=%d "
                   "kkt_hint_fallbacks=%d message='%s'\n",
                   d.n, variant, c_red, eta_full, rr.lmi_min_eig.size() > 0 ? rr.lmi_min_eig[0] : std::nan(""),
                   rr.lmi_min_eig.size() > 1 ? rr.lmi_min_eig[1] : std::nan(""), rr.outer_iterations, rr.phase1_iterations,
                   pq.ipopt_calls, pq.kkt_hint_fallbacks, rr.message.c_str());
      std::fflush(stdout);
      if (!(worst <= 1e-9)) ++bad;  // the certificate; the status is a measurement (printed)
    }
  }
  return bad == 0 ? 0 : 1;
}
