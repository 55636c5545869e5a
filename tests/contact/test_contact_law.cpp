#include <gtest/gtest.h>

#include <cmath>

#include "grainflow/contact/contact_law.hpp"
#include "grainflow/core/input_error.hpp"

using namespace grainflow;

TEST(ContactLaw, DampingRatioInvertsClippedRestitution) {
  for (double e : {0.2, 0.5, 0.8, 0.95}) {
    const double zeta = damping_ratio_for_restitution(e);
    EXPECT_NEAR(clipped_restitution(zeta), e, 1e-12) << "e = " << e;
  }
  EXPECT_EQ(damping_ratio_for_restitution(1.0), 0.0);
}

TEST(ContactLaw, ClippedLawNeedsMoreDampingThanTheUnclippedOne) {
  // unclipped spring-dashpot: e = exp(-pi zeta / sqrt(1 - zeta^2)); clipping removes the
  // attractive end of the contact, so the same e needs a larger zeta
  const double e = 0.5;
  const double zeta_unclipped = -std::log(e) / std::sqrt(M_PI * M_PI + std::log(e) * std::log(e));
  EXPECT_GT(damping_ratio_for_restitution(e), zeta_unclipped);
}

TEST(ContactLaw, UndampedContactLastsHalfAPeriod) {
  EXPECT_NEAR(clipped_duration_times_w0(0.0), M_PI, 1e-14);
  EXPECT_NEAR(clipped_restitution(0.0), 1.0, 1e-14);
}

TEST(ContactLaw, StiffnessFollowsSoftness) {
  ContactSpec spec;
  spec.softness = 1e-4;
  spec.kt_over_kn = 0.5;
  const ContactLaw law = make_contact_law(spec);
  EXPECT_DOUBLE_EQ(law.kn, 1e4);  // k_n = P d / K
  EXPECT_DOUBLE_EQ(law.kt, 5e3);
}

TEST(ContactLaw, RefusesRestitutionOutsideTheClippedRange) {
  EXPECT_THROW(damping_ratio_for_restitution(0.1), InputError);
  EXPECT_THROW(damping_ratio_for_restitution(1.1), InputError);
}
