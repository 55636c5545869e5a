#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/core/random.hpp"
#include "grainflow/measure/exponential_tail.hpp"
#include "grainflow/measure/histogram.hpp"

using namespace grainflow;

namespace {
double integral(const Pdf& p) {
  double s = 0.0;
  for (std::size_t b = 0; b < p.density.size(); ++b) s += p.density[b] * (p.edges[b + 1] - p.edges[b]);
  return s;
}
}  // namespace

TEST(FineHistogram, LinearPdfIntegratesToOneForSignedData) {
  Random rng(1);
  FineHistogram h(0.01);
  for (int k = 0; k < 100000; ++k) h.add(rng.uniform(-3.0, 5.0));
  const Pdf p = h.linear_pdf(100);
  EXPECT_NEAR(integral(p), 1.0, 1e-12);
  EXPECT_LE(p.edges.front(), -3.0 + 1e-12);
  EXPECT_GE(p.edges.back(), 5.0 - 0.011);
  EXPECT_NEAR(p.density[p.density.size() / 2], 1.0 / 8.0, 0.01);
}

TEST(FineHistogram, LogPdfCarriesTheProbabilityAboveItsStart) {
  FineHistogram h(0.001);
  Random rng(2);
  int above = 0;
  for (int k = 0; k < 50000; ++k) {
    const double v = -std::log(1.0 - rng.uniform());
    h.add(v);
    above += v >= 0.1;
  }
  const Pdf p = h.log_pdf(0.1, 1.2);
  EXPECT_NEAR(integral(p), above / 50000.0, 1e-3);
  for (std::size_t b = 1; b + 2 < p.edges.size(); ++b)
    EXPECT_GT(p.edges[b + 1] - p.edges[b], p.edges[b] - p.edges[b - 1] - 2e-3);
}

TEST(FineHistogram, ValuesBeyondTheCapAreCountedAsOverflow) {
  FineHistogram h(1.0, 0.0, 100);
  h.add(5.0);
  h.add(1e9);
  h.add(NAN);
  EXPECT_EQ(h.total(), 1u);
  EXPECT_EQ(h.overflow(), 2u);
  EXPECT_NEAR(integral(h.linear_pdf(10)), 1.0 / 3.0, 1e-12);  // overflow keeps its share
}

TEST(ExponentialTail, RecoversTheDecayRate) {
  Random rng(3);
  FineHistogram h(0.005);
  for (int k = 0; k < 400000; ++k) h.add(-std::log(1.0 - rng.uniform()) / 1.4);
  const TailFit t = exponential_tail(h.linear_pdf(200), 1.0, 1.0);
  ASSERT_TRUE(t.ok);
  EXPECT_NEAR(t.beta, 1.4, 0.04);
}
