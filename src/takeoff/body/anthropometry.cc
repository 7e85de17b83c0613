#include "takeoff/body/anthropometry.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff {
namespace internal {
extern const std::string_view kDeLevaCsv;  // de_leva_csv.cc, generated
}  // namespace internal

namespace {

// Ankle joint centre above the sole as a fraction of stature (Drillis &
// Contini 1966: 0.039 H).
constexpr double kAnkleHeightFraction = 0.039;
// Distance between the hip joint centres / stature (project choice, docs/body_model.md).
constexpr double kHipWidthFraction[2] = {0.105, 0.100};  // female, male
// Distance between the shoulder joint centres / stature (project choice).
constexpr double kShoulderWidthFraction[2] = {0.190, 0.200};

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  return fields;
}

double ParseNumber(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  TAKEOFF_CHECK(end != text.c_str() && *end == '\0');
  return value;
}

std::vector<DeLevaRow> ParseDeLeva(std::string_view csv) {
  std::vector<DeLevaRow> rows;
  std::stringstream stream{std::string(csv)};
  std::string line;
  bool header_seen = false;
  while (std::getline(stream, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      header_seen = true;
      TAKEOFF_CHECK(line.rfind("segment,sex,", 0) == 0);
      continue;
    }
    const std::vector<std::string> f = SplitCsvLine(line);
    TAKEOFF_CHECK(f.size() == 10);
    DeLevaRow row;
    row.segment = f[0];
    TAKEOFF_CHECK(f[1] == "male" || f[1] == "female");
    row.sex = f[1] == "male" ? Sex::kMale : Sex::kFemale;
    row.proximal = f[2];
    row.distal = f[3];
    row.length_m = ParseNumber(f[4]);
    row.mass_fraction = ParseNumber(f[5]);
    row.com_fraction = ParseNumber(f[6]);
    row.rg_frontal = ParseNumber(f[7]);
    row.rg_longitudinal = ParseNumber(f[8]);
    row.rg_sagittal = ParseNumber(f[9]);
    rows.push_back(row);
  }
  return rows;
}

int SexIndex(Sex sex) { return static_cast<int>(sex); }

// rg about (x = sagittal normal, y = frontal normal, z = longitudinal).
Eigen::Vector3d RgOf(const DeLevaRow& row) {
  return Eigen::Vector3d(row.rg_sagittal, row.rg_frontal, row.rg_longitudinal);
}

}  // namespace

void Athlete::Check() const {
  CheckOption(std::isfinite(stature) && stature >= 0.5 && stature <= 2.5, "stature", stature,
              "0.5 <= stature <= 2.5 (metres)");
  CheckOption(std::isfinite(mass) && mass >= 10 && mass <= 250, "mass", mass,
              "10 <= mass <= 250 (kilograms)");
}

Athlete Athlete::Default(Sex sex) {
  Athlete athlete;
  athlete.sex = sex;
  athlete.stature = sex == Sex::kMale ? 1.75 : 1.65;
  athlete.mass = sex == Sex::kMale ? 75.0 : 60.0;
  return athlete;
}

std::string_view EmbeddedDeLevaCsv() { return internal::kDeLevaCsv; }

const std::vector<DeLevaRow>& DeLevaTable() {
  static const std::vector<DeLevaRow> table = ParseDeLeva(internal::kDeLevaCsv);
  return table;
}

const DeLevaRow& DeLevaLookup(std::string_view segment, Sex sex) {
  for (const DeLevaRow& row : DeLevaTable()) {
    if (row.segment == segment && row.sex == sex) return row;
  }
  throw LogicError("de Leva table has no row '" + std::string(segment) + "' for that sex");
}

double DeLevaReferenceStature(Sex sex) { return sex == Sex::kMale ? 1.741 : 1.735; }

BodyDimensions DefaultDimensions(const Athlete& athlete) {
  athlete.Check();
  const Sex sex = athlete.sex;
  const double h_ref = DeLevaReferenceStature(sex);
  const double scale = athlete.stature / h_ref;
  auto len = [&](std::string_view segment) { return DeLevaLookup(segment, sex).length_m; };
  BodyDimensions d;
  auto set = [&](Dimension dim, double reference_metres) {
    d[static_cast<int>(dim)] = reference_metres * scale;
  };
  const double ankle = kAnkleHeightFraction * h_ref;
  const double upper_trunk = len("upper_trunk") + len("mid_trunk");
  const double neck = h_ref - (ankle + len("shank_ankle") + len("thigh") + len("lower_trunk") +
                               upper_trunk + len("head"));
  set(Dimension::kAnkleHeight, ankle);
  set(Dimension::kFootLength, len("foot"));
  set(Dimension::kShankLength, len("shank_ankle"));
  set(Dimension::kThighLength, len("thigh"));
  set(Dimension::kHipWidth, kHipWidthFraction[SexIndex(sex)] * h_ref);
  set(Dimension::kLowerTrunkLength, len("lower_trunk"));
  set(Dimension::kUpperTrunkLength, upper_trunk);
  set(Dimension::kNeckLength, neck);
  set(Dimension::kHeadLength, len("head"));
  set(Dimension::kShoulderWidth, kShoulderWidthFraction[SexIndex(sex)] * h_ref);
  set(Dimension::kShoulderDrop, len("trunk") - len("trunk_mid_shoulder"));
  set(Dimension::kUpperArmLength, len("upper_arm"));
  set(Dimension::kForearmLength, len("forearm"));
  set(Dimension::kHandLength, len("hand_fingertip"));
  return d;
}

DimensionPrior DefaultDimensionPrior(const Athlete& athlete) {
  DimensionPrior prior;
  prior.mean = DefaultDimensions(athlete);
  prior.spread = 0.04 * prior.mean;
  prior.spread[static_cast<int>(Dimension::kHeadLength)] =
      0.02 * prior.mean[static_cast<int>(Dimension::kHeadLength)];
  prior.spread[static_cast<int>(Dimension::kShoulderDrop)] = 0.01 * athlete.stature;
  return prior;
}

std::array<SegmentInertiaFractions, kNumSegments> SegmentInertiaTable(Sex sex) {
  std::array<SegmentInertiaFractions, kNumSegments> table{};
  auto at = [&](Segment s) -> SegmentInertiaFractions& { return table[static_cast<int>(s)]; };
  // A de Leva row whose proximal landmark is our spine_start.
  auto direct = [&](Segment s, std::string_view name) {
    const DeLevaRow& row = DeLevaLookup(name, sex);
    at(s) = {row.mass_fraction, row.com_fraction, RgOf(row)};
  };
  // A row whose proximal landmark is our spine_end.
  auto reversed = [&](Segment s, std::string_view name) {
    const DeLevaRow& row = DeLevaLookup(name, sex);
    at(s) = {row.mass_fraction, 1.0 - row.com_fraction, RgOf(row)};
  };
  reversed(Segment::kHead, "head");
  reversed(Segment::kLowerTrunk, "lower_trunk");
  for (Segment s : {Segment::kLeftUpperArm, Segment::kRightUpperArm}) direct(s, "upper_arm");
  for (Segment s : {Segment::kLeftForearm, Segment::kRightForearm}) direct(s, "forearm");
  for (Segment s : {Segment::kLeftHand, Segment::kRightHand}) direct(s, "hand_fingertip");
  for (Segment s : {Segment::kLeftThigh, Segment::kRightThigh}) direct(s, "thigh");
  for (Segment s : {Segment::kLeftShank, Segment::kRightShank}) direct(s, "shank_ankle");
  for (Segment s : {Segment::kLeftFoot, Segment::kRightFoot}) direct(s, "foot");

  // Upper trunk = de Leva's mid_trunk (XIPH-OMPH) + upper_trunk (SUPR-XIPH);
  // our spine runs up from OMPH. Combine COMs and inertias (parallel axes).
  {
    const DeLevaRow& mid = DeLevaLookup("mid_trunk", sex);
    const DeLevaRow& up = DeLevaLookup("upper_trunk", sex);
    const double length = mid.length_m + up.length_m;
    const double z_mid = mid.length_m * (1.0 - mid.com_fraction);
    const double z_up = mid.length_m + up.length_m * (1.0 - up.com_fraction);
    const double m = mid.mass_fraction + up.mass_fraction;
    const double z = (mid.mass_fraction * z_mid + up.mass_fraction * z_up) / m;
    Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  // per unit body mass
    for (const auto& [row, z_part] : {std::pair{&mid, z_mid}, std::pair{&up, z_up}}) {
      const Eigen::Vector3d rg = RgOf(*row) * row->length_m;
      const double offset_sq = (z_part - z) * (z_part - z);
      inertia += row->mass_fraction * rg.cwiseProduct(rg);
      inertia.x() += row->mass_fraction * offset_sq;
      inertia.y() += row->mass_fraction * offset_sq;
    }
    at(Segment::kUpperTrunk) = {m, z / length, (inertia / m).cwiseSqrt() / length};
  }
  double total = 0;
  for (const SegmentInertiaFractions& f : table) total += f.mass_fraction;
  for (SegmentInertiaFractions& f : table) f.mass_fraction /= total;
  return table;
}

std::array<SegmentShape, kNumSegments> DefaultSegmentShapes(const Skeleton& skeleton) {
  const double h = skeleton.Stature();
  std::array<SegmentShape, kNumSegments> shapes{};
  auto set = [&](Segment s, double wp, double wd, double dp, double dd, double exponent,
                 bool dome = false) {
    shapes[static_cast<int>(s)] = {wp * h, wd * h, dp * h, dd * h, exponent, dome};
  };
  // Half widths / half depths as fractions of stature (docs/body_model.md).
  set(Segment::kLowerTrunk, 0.095, 0.085, 0.065, 0.060, 2.5);
  set(Segment::kUpperTrunk, 0.085, 0.095, 0.060, 0.068, 2.5);
  set(Segment::kNeck, 0.033, 0.033, 0.035, 0.035, 2.0);
  set(Segment::kHead, 0.044, 0.044, 0.056, 0.056, 2.0, true);
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    set(left ? Segment::kLeftClavicle : Segment::kRightClavicle, 0.030, 0.035, 0.040, 0.035, 2.0);
    set(left ? Segment::kLeftUpperArm : Segment::kRightUpperArm, 0.028, 0.023, 0.030, 0.025, 2.0);
    set(left ? Segment::kLeftForearm : Segment::kRightForearm, 0.022, 0.016, 0.020, 0.013, 2.0);
    set(left ? Segment::kLeftHand : Segment::kRightHand, 0.010, 0.006, 0.024, 0.018, 2.0);
    set(left ? Segment::kLeftThigh : Segment::kRightThigh, 0.050, 0.033, 0.052, 0.035, 2.0);
    set(left ? Segment::kLeftShank : Segment::kRightShank, 0.031, 0.019, 0.034, 0.020, 2.0);
    // Foot: depth is vertical; as thick as the ankle height, so the sole is on the floor.
    const double half_height = 0.5 * skeleton.dimension(Dimension::kAnkleHeight) / h;
    set(left ? Segment::kLeftFoot : Segment::kRightFoot, 0.022, 0.029, half_height, half_height,
        2.5);
  }
  return shapes;
}

}  // namespace takeoff
