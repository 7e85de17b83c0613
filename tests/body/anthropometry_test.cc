#include "takeoff/body/anthropometry.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

TEST(DeLeva, EmbeddedTableMatchesTheShippedCsv) {
  std::ifstream file(TAKEOFF_SOURCE_DIR "/data/de_leva_1996_segments.csv", std::ios::binary);
  ASSERT_TRUE(file.good());
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(std::string(EmbeddedDeLevaCsv()), text.str());
}

TEST(DeLeva, ParsesEveryRow) {
  EXPECT_EQ(DeLevaTable().size(), 32u);
  const DeLevaRow& thigh = DeLevaLookup("thigh", Sex::kMale);
  EXPECT_EQ(thigh.proximal, "HJC");
  EXPECT_DOUBLE_EQ(thigh.length_m, 0.4222);
  EXPECT_DOUBLE_EQ(thigh.mass_fraction, 0.1416);
  EXPECT_DOUBLE_EQ(DeLevaLookup("hand_fingertip", Sex::kFemale).rg_sagittal, 0.208);
  EXPECT_THROW(DeLevaLookup("tail", Sex::kMale), LogicError);
}

TEST(DefaultDimensions, ChainSumsToStature) {
  for (Sex sex : {Sex::kFemale, Sex::kMale}) {
    for (double stature : {1.40, 1.55, 1.65, 1.75, 1.90, 2.05}) {
      Athlete athlete = Athlete::Default(sex);
      athlete.stature = stature;
      const Skeleton skeleton(DefaultDimensions(athlete));
      ASSERT_NEAR(skeleton.Stature(), stature, 1e-12);
      ASSERT_GT(skeleton.dimension(Dimension::kNeckLength), 0.02 * stature);
    }
  }
}

TEST(SegmentInertiaTable, MassFractionsSumToOne) {
  for (Sex sex : {Sex::kFemale, Sex::kMale}) {
    double total = 0;
    for (const SegmentInertiaFractions& f : SegmentInertiaTable(sex)) total += f.mass_fraction;
    EXPECT_NEAR(total, 1.0, 1e-12);
    const auto table = SegmentInertiaTable(sex);
    EXPECT_EQ(table[static_cast<int>(Segment::kNeck)].mass_fraction, 0.0);
    // Upper trunk = de Leva's upper + mid trunk (before normalisation ~ the same).
    const double upper = DeLevaLookup("upper_trunk", sex).mass_fraction +
                         DeLevaLookup("mid_trunk", sex).mass_fraction;
    EXPECT_NEAR(table[static_cast<int>(Segment::kUpperTrunk)].mass_fraction, upper, 2e-4);
  }
}

TEST(DimensionPrior, IsSymmetricAndPositive) {
  const DimensionPrior prior = DefaultDimensionPrior(Athlete::Default(Sex::kMale));
  EXPECT_TRUE((prior.spread.array() > 0).all());
  EXPECT_EQ(prior.mean, DefaultDimensions(Athlete::Default(Sex::kMale)));
}

TEST(Athlete, CheckRejectsNonsense) {
  Athlete athlete;
  athlete.stature = 0.2;
  EXPECT_THROW(athlete.Check(), InvalidOptions);
  athlete = Athlete();
  athlete.mass = -1;
  EXPECT_THROW(athlete.Check(), InvalidOptions);
  EXPECT_NO_THROW(Athlete::Default(Sex::kMale).Check());
}

}  // namespace
}  // namespace takeoff
