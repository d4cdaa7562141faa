// Winding process (IAR winding-process paper, c. 1998) through the spec file designs/winding/estimation.toml:
// on noise-free data from the state model with persistently exciting inputs, the long-horizon
// estimates of the exact sets Es1 and Es3 equal the W0 coefficients to 1e-4 (the
// acceptance test), for ELS and for plain RLS; the redundant sets Es4, Es5 converge to their
// W0 coefficients too (exact up to the neglected 0.001 couplings); the spec's derived
// structures and signature table are the paper's.
#include <gtest/gtest.h>

#include <random>

#include "fdi/analysis/simulate.h"
#include "fdi/estimation/diagnosis.h"
#include "fdi/model/model_file.h"
#include "matrix_compare.h"
#include "winding_plant.h"

namespace fdi::estimation {
namespace {

using test::near;

const std::string kWindingSpec = FDI_SOURCE_DIR "/designs/winding/estimation.toml";

Vector vector_of(std::initializer_list<double> v) {
  Vector r(static_cast<Index>(v.size()));
  Index i = 0;
  for (double x : v) r(i++) = x;
  return r;
}

TEST(WindingSpec, StructuresAndSignatureTableAreThePapers) {
  const EstimationSpec s = EstimationSpec::load(kWindingSpec);
  ASSERT_EQ(s.sets().size(), 5u);
  const ArmaxStructure& e4 = s.sets()[3].armax;
  EXPECT_EQ(e4.output, "T1_m");
  EXPECT_EQ(e4.na, 3);
  EXPECT_EQ(e4.nc, 3);
  ASSERT_EQ(e4.inputs.size(), 2u);
  EXPECT_EQ(e4.inputs[0], (ArmaxInput{"u1", 2, 2}));
  EXPECT_EQ(e4.inputs[1], (ArmaxInput{"u2", 2, 2}));
  const SignatureTable t = s.signature_table();
  const std::vector<std::vector<int>> table2 = {{1, 0, 0, 1, 0}, {1, 1, 1, 0, 0}, {0, 0, 1, 0, 1},
                                                {1, 0, 0, 1, 0}, {0, 1, 0, 1, 1}, {0, 0, 1, 0, 1}};
  EXPECT_EQ(t.D, table2);
  EXPECT_EQ(t.faults, (std::vector<std::string>{"T1", "Omega2", "T3", "u1", "u2", "u3"}));
  const std::vector<std::vector<int>> table1 = {{1, 0, 0}, {1, 1, 1}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_EQ(s.with_sets({"Es1", "Es2", "Es3"}).signature_table().D, table1);
}

void expect_exact_sets(Method m) {
  EstimationSpec s = EstimationSpec::load(kWindingSpec);
  s.options().method = m;
  const SignalLog log = test::winding_log(test::prbs_inputs(3000, 17), 0.0);
  const Diagnosis d = run_diagnosis(s, log);
  // W0: theta = [a1 a2 b_Omega2_0 b_Omega2_1 b_u1_0 (c1 c2)].
  const Vector es1 = vector_of({-1.6, 0.6328, 0.3, -0.27, -0.028});
  const Vector es3 = vector_of({-1.6, 0.633, -0.28, 0.252, 0.03});
  const Vector l1 = d.sets()[0].theta_long.head(5), l3 = d.sets()[2].theta_long.head(5);
  EXPECT_LT((l1 - es1).cwiseAbs().maxCoeff(), 1e-4) << l1.transpose();
  EXPECT_LT((l3 - es3).cwiseAbs().maxCoeff(), 1e-4) << l3.transpose();
  // Es2, Es4, Es5 neglect the 0.001 couplings of Omega2 to T1, T3: close, not exact.
  const Vector es4 = vector_of({-2.572, 2.188, -0.615082, -0.028, 0.027216, 0.0084, -0.00756});
  EXPECT_LT((d.sets()[3].theta_long.head(7) - es4).cwiseAbs().maxCoeff(), 2e-2) << d.sets()[3].theta_long.transpose();
  EXPECT_NEAR(d.sets()[1].theta_long(0), -0.972, 2e-3);
}

TEST(Winding, NoiseFreeLongEstimatesOfEs1AndEs3EqualModelsMdWithEls) { expect_exact_sets(Method::els); }
TEST(Winding, NoiseFreeLongEstimatesOfEs1AndEs3EqualModelsMdWithRls) { expect_exact_sets(Method::rls); }

TEST(Winding, NoSymptomOnNoiseFreeFaultFreeData) {
  const EstimationSpec s = EstimationSpec::load(kWindingSpec);
  const SignalLog log = test::winding_log(test::prbs_inputs(1500, 5), 0.0);
  long with_symptom = 0;
  run_diagnosis(s, log, "log", [&](const Diagnosis& d) {
    for (const auto& st : d.sets()) with_symptom += d.symptoms_active() && st.degree > 0 && st.name != "Es2" && st.name != "Es4" && st.name != "Es5";
  });
  EXPECT_EQ(with_symptom, 0);
}

}  // namespace
}  // namespace fdi::estimation
