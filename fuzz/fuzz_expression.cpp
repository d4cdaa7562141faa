// libFuzzer harness: the expression compiler, then both evaluations of what it accepts (the
// names x, y, u, t, a are variables 0..4; any other name is unknown).
#include <array>

#include "fdi/model/expression.h"
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::array<std::string_view, 5> names = {"x", "y", "u", "t", "a"};
  const fdi::NameResolver resolve = [](std::string_view n) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (n == names[i]) return i;
    return std::nullopt;
  };
  try {
    const fdi::Expression e = fdi::Expression::compile(fdi::fuzz::text(data, size), resolve);
    const std::array<double, 5> v = {0.5, -2.0, 3.0, 1e-3, 7.0};
    (void)e.evaluate(v);
    const std::array<fdi::Interval, 5> box = {fdi::Interval(0.4, 0.6), fdi::Interval(-2.0), fdi::Interval(-1.0, 3.0),
                                              fdi::Interval(0.0, 1e-3), fdi::Interval(7.0)};
    (void)e.evaluate_interval(box);
  } catch (const fdi::ExpressionError&) {
  } catch (const fdi::NumericalError&) {
  }
  return 0;
}
