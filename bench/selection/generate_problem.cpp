// generate_problem: a large seeded diagnosis problem for `fdi select`, written as fdi-model/1 TOML.
//
// The plant is a building of N thermal zones (n = N states, the zone temperatures T_i, lumped RC
// model): C_i T_i' = sum_j G_ij (T_j - T_i) - G_oi T_i + Q_i + D_i + W_i, temperatures relative
// to the outside, C_i in kWh/K, conductances in kW/K, time in hours. The zones lie on a grid of
// ceil(sqrt N) columns (walls to the right and below) plus random extra walls (each other pair with
// probability links/N). The conductances are seeded nominal values (fixed parameters) times
// uncertain factors in a box:
//   theta  in [0.9, 1.1]    indoor air-exchange factor of all inner walls,
//   uo     in [0.8, 1.2]    envelope (outside-wall) factor, wind and insulation,
//   ks_s   in [0.85, 1.15]  factor of the inner walls of wing s (s = 1..P-2: the zones cut into P-2
//                           consecutive wings, a wall in the wing of its lower-numbered zone),
// so an inner wall conducts theta * ks_s * G_ij and the entries of A are multi-affine in the P
// uncertain parameters. Inputs: `actuators` heaters Q (a fault on each), `disturbances` unknown
// heat gains D (occupancy, sun; decoupled exactly) in other zones, two noise heat inputs W;
// outputs: temperature sensors in distinct zones, one additive sensor fault each, so
// faults = actuators + sensors. Every draw comes from std::mt19937_64 (the standard fixes its
// sequence) with the seed, mapped to [0, 1) by the top 53 bits (not uniform_real_distribution,
// whose mapping is the library's), and the values are printed rounded to 4 significant digits:
// one seed and size give one file on every platform.
//
// The exact decoupling of d leaves a nullspace of dimension q = sensors - disturbances (generic),
// so `fdi select` has up to sum_{k < q} C(faults, k) candidate signatures (decoupling up to q - 1
// faults; the network's structure allows fewer), each costing one design and (3^P grid or 2^P
// vertices) + DIRECT-L + BOBYQA H-inf evaluations of order about n + the generator's order
// (fdi/selection/robustness.h).
//
//   generate_problem [--zones N] [--faults F] [--actuators A] [--disturbances D] [--uncertain P]
//                    [--links L] [--seed S] -o FILE
//   defaults: N 20, F 12, A 4, D 5, P 6, L 2, S 1 (n = 20, 8 sensors, q = 3)
//
// Bad arguments: one line naming the option and the problem on stderr, exit 2, no file written.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

struct Size {
  int zones = 20, faults = 12, actuators = 4, disturbances = 5, uncertain = 6;
  double links = 2.0;
  long seed = 1;
  std::string output;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

long parse_integer(const std::string& option, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0)
    throw UsageError(option + ": expected an integer, found \"" + text + "\"");
  if (v < lo || v > hi)
    throw UsageError(option + ": " + text + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

double parse_number(const std::string& option, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !(v >= lo && v <= hi))
    throw UsageError(option + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "], found \"" + text + "\"");
  return v;
}

Size parse(int argc, char** argv) {
  Size s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::printf(
          "generate_problem [--zones N] [--faults F] [--actuators A] [--disturbances D] [--uncertain P] "
          "[--links L] [--seed S] -o FILE\n  a seeded thermal-zone network as fdi-model/1 (the header of "
          "bench/selection/generate_problem.cpp says what it is)\n");
      std::exit(0);
    }
    if (i + 1 >= argc) throw UsageError(a + ": missing value");
    const std::string v = argv[++i];
    if (a == "--zones") s.zones = static_cast<int>(parse_integer(a, v, 2, 500));
    else if (a == "--faults") s.faults = static_cast<int>(parse_integer(a, v, 2, 64));
    else if (a == "--actuators") s.actuators = static_cast<int>(parse_integer(a, v, 1, 64));
    else if (a == "--disturbances") s.disturbances = static_cast<int>(parse_integer(a, v, 0, 64));
    else if (a == "--uncertain") s.uncertain = static_cast<int>(parse_integer(a, v, 3, 20));
    else if (a == "--links") s.links = parse_number(a, v, 0.0, 50.0);
    else if (a == "--seed") s.seed = parse_integer(a, v, 0, 2147483647L);
    else if (a == "-o" || a == "--output") s.output = v;
    else throw UsageError(a + ": unknown option");
  }
  if (s.output.empty()) throw UsageError("-o: the output file is required");
  const int sensors = s.faults - s.actuators;
  if (sensors <= s.disturbances)
    throw UsageError("--faults: " + std::to_string(s.faults) + " faults with " + std::to_string(s.actuators) +
                     " actuators leave " + std::to_string(sensors) + " sensors, need more than the " +
                     std::to_string(s.disturbances) + " disturbances");
  if (s.actuators + s.disturbances > s.zones)
    throw UsageError("--zones: " + std::to_string(s.zones) + " zones cannot hold " + std::to_string(s.actuators) +
                     " heaters and " + std::to_string(s.disturbances) + " disturbances in distinct zones");
  if (sensors > s.zones)
    throw UsageError("--faults: " + std::to_string(sensors) + " sensors exceed the " + std::to_string(s.zones) +
                     " zones");
  if (s.uncertain - 2 > s.zones)
    throw UsageError("--uncertain: " + std::to_string(s.uncertain - 2) + " wings exceed the " +
                     std::to_string(s.zones) + " zones");
  return s;
}

// Seeded numbers, the same on every platform.
class Draw {
 public:
  explicit Draw(long seed) : gen_(static_cast<std::uint64_t>(seed)) {}
  double unit() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double between(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int index(int n) { return std::min(n - 1, static_cast<int>(unit() * n)); }  // 0..n-1
  // k distinct values of 0..n-1 (partial Fisher-Yates), in drawing order.
  std::vector<int> distinct(int k, int n) {
    std::vector<int> pool(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) pool[static_cast<std::size_t>(i)] = i;
    for (int i = 0; i < k; ++i) std::swap(pool[static_cast<std::size_t>(i)], pool[static_cast<std::size_t>(i + index(n - i))]);
    return {pool.begin(), pool.begin() + k};
  }

 private:
  std::mt19937_64 gen_;
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

std::string quoted_list(const std::string& prefix, const std::vector<int>& zones, const std::string& suffix = "") {
  std::string s = "[";
  for (std::size_t i = 0; i < zones.size(); ++i)
    s += (i ? ", \"" : "\"") + prefix + std::to_string(zones[i] + 1) + suffix + "\"";
  return s + "]";
}

// A matrix of expression strings ("0" entries written as the number 0).
std::string matrix(const std::string& key, const std::vector<std::vector<std::string>>& rows) {
  std::string s = key + " = [";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s += i ? ",\n      [" : "[";
    for (std::size_t j = 0; j < rows[i].size(); ++j) {
      if (j) s += ", ";
      s += rows[i][j] == "0" ? "0" : "\"" + rows[i][j] + "\"";
    }
    s += "]";
  }
  return s + "]\n";
}

std::string generate(const Size& z, const std::string& command) {
  Draw draw(z.seed);
  const int N = z.zones, wings = z.uncertain - 2, sensors = z.faults - z.actuators;
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(N))));
  std::vector<double> cap(static_cast<std::size_t>(N)), envelope(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) {
    cap[static_cast<std::size_t>(i)] = std::stod(num(draw.between(0.5, 2.0)));        // kWh/K
    envelope[static_cast<std::size_t>(i)] = std::stod(num(draw.between(0.05, 0.2)));  // kW/K
  }
  // Walls: the grid, then the random extra ones; each with its nominal conductance.
  std::set<std::pair<int, int>> walls;
  for (int i = 0; i < N; ++i) {
    if (i % cols + 1 < cols && i + 1 < N) walls.insert({i, i + 1});
    if (i + cols < N) walls.insert({i, i + cols});
  }
  for (int i = 0; i < N; ++i)
    for (int j = i + 2; j < N; ++j)
      if (!walls.count({i, j}) && draw.unit() < z.links / N) walls.insert({i, j});
  std::vector<std::pair<std::pair<int, int>, double>> wall;
  for (const auto& e : walls) wall.push_back({e, std::stod(num(draw.between(0.2, 1.0)))});  // kW/K
  // Heaters and disturbances in distinct zones (a disturbance in a heated zone would hide that
  // heater's fault); the noise in any two zones; the sensors in distinct zones.
  const std::vector<int> forced = draw.distinct(z.actuators + z.disturbances, N);
  const std::vector<int> heat = sorted({forced.begin(), forced.begin() + z.actuators});
  const std::vector<int> gain = sorted({forced.begin() + z.actuators, forced.end()});
  const std::vector<int> noise = sorted(draw.distinct(2, N));
  const std::vector<int> sensed = sorted(draw.distinct(sensors, N));

  const auto zone = [](int i) { return std::to_string(i + 1); };
  const auto wing = [&](int i) { return 1 + i * wings / N; };
  const auto conductance = [&](int i, int j) {
    const int a = std::min(i, j), b = std::max(i, j);
    return "theta*ks" + std::to_string(wing(a)) + "*G" + zone(a) + "_" + zone(b);
  };
  std::vector<std::vector<std::string>> A(static_cast<std::size_t>(N), std::vector<std::string>(static_cast<std::size_t>(N), "0"));
  for (int i = 0; i < N; ++i) {
    std::string diag = "uo*Go" + zone(i);
    for (const auto& [e, g] : wall) {
      if (e.first != i && e.second != i) continue;
      const int j = e.first == i ? e.second : e.first;
      diag += " + " + conductance(i, j);
      A[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = conductance(i, j) + "/C" + zone(i);
    }
    A[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)] = "-(" + diag + ")/C" + zone(i);
  }
  const auto heat_inputs = [&](const std::vector<int>& in) {
    std::vector<std::vector<std::string>> B(static_cast<std::size_t>(N), std::vector<std::string>(in.size(), "0"));
    for (std::size_t j = 0; j < in.size(); ++j) B[static_cast<std::size_t>(in[j])][j] = "1/C" + zone(in[j]);
    return B;
  };
  std::vector<std::vector<std::string>> C(sensed.size(), std::vector<std::string>(static_cast<std::size_t>(N), "0"));
  for (std::size_t i = 0; i < sensed.size(); ++i) C[i][static_cast<std::size_t>(sensed[i])] = "1";

  std::vector<std::string> faults;
  for (int i : heat) faults.push_back("f_Q" + zone(i));
  for (int i : sensed) faults.push_back("f_T" + zone(i) + "_m");
  std::string fault_list = "[";
  for (std::size_t i = 0; i < faults.size(); ++i) fault_list += (i ? ", \"" : "\"") + faults[i] + "\"";
  fault_list += "]";

  std::ostringstream t;
  t << "# Generated by bench/selection/generate_problem (" << command << ").\n"
    << "# " << N << " thermal zones (lumped RC, temperatures relative to the outside; C in kWh/K, G in kW/K,\n"
    << "# time in hours), " << wall.size() << " inner walls conducting theta*ks_s*G_ij, envelopes uo*Go_i: A is\n"
    << "# multi-affine in the " << z.uncertain << " uncertain parameters. Size: n = " << N << ", " << z.faults
    << " faults (" << z.actuators << " heater, " << sensors << " sensor), " << z.disturbances
    << " disturbances, seed " << z.seed << ".\n"
    << "format = \"fdi-model/1\"\n"
    << "name   = \"" << N << " thermal zones, " << z.faults << " faults, " << z.uncertain
    << " uncertain parameters (generate_problem seed " << z.seed << ")\"\n"
    << "domain = \"continuous\"\n\n";
  std::vector<int> all(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) all[static_cast<std::size_t>(i)] = i;
  t << "states  = " << quoted_list("T", all) << "\n"
    << "outputs = " << quoted_list("T", sensed, "_m") << "\n\n"
    << "[inputs]\n"
    << "u = " << quoted_list("Q", heat) << "\n";
  if (!gain.empty()) t << "d = " << quoted_list("D", gain) << "\n";
  t << "w = " << quoted_list("W", noise) << "\n"
    << "f = " << fault_list << "\n\n"
    << "[parameters]\n"
    << "theta = { nominal = 1, min = 0.9, max = 1.1 }\n"
    << "uo    = { nominal = 1, min = 0.8, max = 1.2 }\n";
  for (int s = 1; s <= wings; ++s) t << "ks" << s << " = { nominal = 1, min = 0.85, max = 1.15 }\n";
  for (int i = 0; i < N; ++i) t << "C" << zone(i) << " = " << num(cap[static_cast<std::size_t>(i)]) << "\n";
  for (int i = 0; i < N; ++i) t << "Go" << zone(i) << " = " << num(envelope[static_cast<std::size_t>(i)]) << "\n";
  for (const auto& [e, g] : wall) t << "G" << zone(e.first) << "_" << zone(e.second) << " = " << num(g) << "\n";
  t << "\n[matrices]\n" << matrix("A ", A) << matrix("Bu", heat_inputs(heat));
  if (!gain.empty()) t << matrix("Bd", heat_inputs(gain));
  t << matrix("Bw", heat_inputs(noise)) << matrix("C ", C) << "\n";
  for (int i : heat) t << "[[faults]]\nname = \"f_Q" << zone(i) << "\"\nactuator = \"Q" << zone(i) << "\"\n\n";
  for (int i : sensed) t << "[[faults]]\nname = \"f_T" << zone(i) << "_m\"\nsensor = \"T" << zone(i) << "_m\"\n\n";
  return t.str();
}

}  // namespace

int main(int argc, char** argv) {
  Size z;
  try {
    z = parse(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "generate_problem: %s\n", e.what());
    return 2;
  }
  std::string command = "generate_problem";
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "-o" || std::string(argv[i]) == "--output") ++i;
    else command += std::string(" ") + argv[i];
  const std::string text = generate(z, command);
  // Whole or not at all: a temporary beside the target, renamed over it.
  const std::string tmp = z.output + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      std::fprintf(stderr, "generate_problem: %s: cannot write\n", z.output.c_str());
      return 2;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, z.output, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    std::fprintf(stderr, "generate_problem: %s: %s\n", z.output.c_str(), ec.message().c_str());
    return 2;
  }
  return 0;
}
