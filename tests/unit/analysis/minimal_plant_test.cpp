// minimal_plant: a transfer-function model on its minimal realization (order = McMillan degree,
// same transfer matrix at sampled points, signals kept, states z1..), a [matrices] model as
// written (its own states).
#include "fdi/analysis/minimal_plant.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

namespace fdi {
namespace {

CMatrix at(const StateSpace& s, Complex l) {
  if (s.order() == 0) return s.D().cast<Complex>();
  const CMatrix P = l * s.E().cast<Complex>() - s.A().cast<Complex>();
  return s.C().cast<Complex>() * P.fullPivLu().solve(s.B().cast<Complex>()) + s.D().cast<Complex>();
}

TEST(MinimalPlant, TransferModelOnItsMinimalRealization) {
  // (s+1)/((s+1)(s+2)) has McMillan degree 1; s is improper (2 states, rank E 1): order 3.
  const Model m = Model::parse(R"toml(format = "fdi-model/1"
name = "common factor and a derivative"
outputs = ["y1", "y2"]
[inputs]
u = ["u1"]
f = ["f1"]
[transfer]
u = [["(s+1)/((s+1)*(s+2))"], ["s"]]
f = [["1"], ["0"]]
)toml", "mp.toml");
  const StateSpace exact = m.evaluate(), p = minimal_plant(m);
  EXPECT_EQ(exact.order(), 4);  // 2 (the denominator) + 2 (s: a nilpotent pair)
  EXPECT_EQ(p.order(), 3);
  EXPECT_TRUE(p.is_descriptor());
  for (Complex l : {Complex(0.3, 0.7), Complex(-1.1, 2.0), Complex(4.0, -1.0)}) {
    const CMatrix a = at(exact, l), b = at(p, l);
    EXPECT_LE((a - b).norm(), 1e-12 * a.norm());
  }
  ASSERT_EQ(p.inputs().size(), exact.inputs().size());
  for (std::size_t i = 0; i < p.inputs().size(); ++i) EXPECT_EQ(p.inputs()[i].name, exact.inputs()[i].name);
  EXPECT_EQ(p.outputs()[1].name, "y2");
  EXPECT_EQ(p.states()[0].name, "z1");
}

TEST(MinimalPlant, MatrixModelAsWritten) {
  const Model m = Model::parse(R"toml(format = "fdi-model/1"
name = "two states, one not seen"
states = ["x1", "x2"]
outputs = ["y"]
[inputs]
u = ["u"]
[matrices]
A = [[-1, 0], [0, -2]]
Bu = [[1], [1]]
C = [[1, 0]]
)toml", "mm.toml");
  const StateSpace p = minimal_plant(m);
  EXPECT_EQ(p.order(), 2);
  EXPECT_EQ(p.states()[1].name, "x2");
}

}  // namespace
}  // namespace fdi
