#include "takeoff/synth/body_mesh.h"

#include <algorithm>
#include <cmath>

namespace takeoff::synth {
namespace {

constexpr int kRings = 14;
constexpr int kSides = 14;

Eigen::Vector3f RandomColour(std::mt19937* rng) {
  std::uniform_real_distribution<float> u(0.05f, 0.95f);
  return {u(*rng), u(*rng), u(*rng)};
}

bool IsUpperArm(Segment s) { return s == Segment::kLeftUpperArm || s == Segment::kRightUpperArm; }
bool IsForearm(Segment s) { return s == Segment::kLeftForearm || s == Segment::kRightForearm; }
bool IsThigh(Segment s) { return s == Segment::kLeftThigh || s == Segment::kRightThigh; }
bool IsShank(Segment s) { return s == Segment::kLeftShank || s == Segment::kRightShank; }
bool IsFoot(Segment s) { return s == Segment::kLeftFoot || s == Segment::kRightFoot; }

// Albedo of a surface point: segment, fraction along the spine, angle.
Eigen::Vector3f Albedo(const Outfit& o, Segment s, double along, double theta,
                       const Eigen::Vector3d& point_in_segment) {
  if (s == Segment::kHead) {
    // Hair covers the top and the back of the head.
    const bool hair = along > 0.55 || (along > 0.2 && std::sin(theta) < -0.3);
    return hair ? o.hair : o.skin;
  }
  if (s == Segment::kUpperTrunk || (s == Segment::kLowerTrunk && along > 0.45)) {
    if (o.stripe_period > 0 && std::sin(2 * M_PI * point_in_segment.z() / o.stripe_period) > 0.6) {
      return o.top_stripe;
    }
    return o.top;
  }
  if (s == Segment::kLowerTrunk) return o.bottom;
  if (IsUpperArm(s)) return (o.long_sleeves || along < 0.45) ? o.top : o.skin;
  if (IsForearm(s)) return o.long_sleeves ? o.top : o.skin;
  if (IsThigh(s)) return (o.long_legs || along < 0.55) ? o.bottom : o.skin;
  if (IsShank(s)) return (o.long_legs && along < 0.85) ? o.bottom : o.skin;
  if (IsFoot(s)) return o.shoes;
  return o.skin;  // neck, hands
}

}  // namespace

Outfit SampleOutfit(std::mt19937* rng, const Eigen::Vector3f& low_contrast_with) {
  Outfit o;
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float tone = 0.25f + 0.6f * u(*rng);
  o.skin = Eigen::Vector3f(0.55f, 0.65f, 0.85f) * tone + Eigen::Vector3f(0.05f, 0.05f, 0.05f);
  o.top = u(*rng) < 0.2f ? (low_contrast_with + Eigen::Vector3f::Constant(0.06f)).cwiseMin(1.0f)
                         : RandomColour(rng);
  o.top_stripe = RandomColour(rng);
  o.bottom = RandomColour(rng);
  o.hair = Eigen::Vector3f(0.05f, 0.08f, 0.12f) + Eigen::Vector3f(0.3f, 0.4f, 0.5f) * u(*rng) * 0.6f;
  o.shoes = RandomColour(rng);
  o.long_sleeves = u(*rng) < 0.4f;
  o.long_legs = u(*rng) < 0.5f;
  o.stripe_period = u(*rng) < 0.5f ? 0.08 + 0.1 * u(*rng) : 0.0;
  o.build = 0.85 + 0.35 * u(*rng);
  return o;
}

BodyMesh::BodyMesh(const Skeleton& skeleton, const Outfit& outfit) {
  const auto shapes = DefaultSegmentShapes(skeleton);
  for (int si = 0; si < kNumSegments; ++si) {
    const Segment segment = static_cast<Segment>(si);
    if (segment == Segment::kLeftClavicle || segment == Segment::kRightClavicle) continue;
    const SegmentGeometry& g = skeleton.geometry(segment);
    const SegmentShape& shape = shapes[si];
    const Segment parent = GetSegmentInfo(segment).parent;
    const Eigen::Vector3d spine = g.spine_end - g.spine_start;
    const double length = spine.norm();
    if (length < 1e-6) continue;
    const Eigen::Vector3d axis = spine / length;
    const Eigen::Vector3d width_axis = g.width_axis;
    const Eigen::Vector3d depth_axis = g.depth_axis;
    const double build = IsFoot(segment) || segment == Segment::kHead ? 1.0 : outfit.build;
    const int first = static_cast<int>(rest_.size());
    // Rings run past the spine's ends by a rounded cap.
    for (int r = 0; r <= kRings; ++r) {
      const double s = static_cast<double>(r) / kRings;  // 0..1 over the mesh
      const double cap = 0.12;
      const double along = (s - cap) / (1.0 - 2 * cap);  // <0 and >1 in the caps
      const double a = std::clamp(along, 0.0, 1.0);
      double half_w = build * (shape.half_width_proximal +
                               (shape.half_width_distal - shape.half_width_proximal) * a);
      double half_d = build * (shape.half_depth_proximal +
                               (shape.half_depth_distal - shape.half_depth_proximal) * a);
      // Muscle bulge in the middle; rounded (elliptic) caps at the ends.
      const double bulge = segment == Segment::kHead ? 1.0 : 1.0 + 0.08 * std::sin(M_PI * a);
      double end_scale = 1.0;
      if (along < 0) end_scale = std::sqrt(std::max(0.0, 1.0 - std::pow(along / (cap / (1 - 2 * cap)), 2)));
      if (along > 1) end_scale = std::sqrt(std::max(0.0, 1.0 - std::pow((along - 1) / (cap / (1 - 2 * cap)), 2)));
      if (segment == Segment::kHead) end_scale *= std::sqrt(std::max(0.05, 1.0 - std::pow(2 * a - 1, 2)));
      half_w *= bulge * std::max(end_scale, 0.05);
      half_d *= bulge * std::max(end_scale, 0.05);
      const double cap_length = std::min(half_w, half_d) * 0.9;
      const double d = along < 0 ? along / (cap / (1 - 2 * cap)) * cap_length
                                 : (along > 1 ? length + (along - 1) / (cap / (1 - 2 * cap)) * cap_length
                                              : along * length);
      for (int k = 0; k < kSides; ++k) {
        const double theta = 2 * M_PI * k / kSides;
        const double c = std::cos(theta);
        const double sn = std::sin(theta);
        Vertex v;
        v.segment = segment;
        v.parent = parent;
        v.in_segment = g.spine_start + axis * d + width_axis * (half_w * c) + depth_axis * (half_d * sn);
        v.normal_in_segment = (width_axis * (c / std::max(half_w, 1e-4)) +
                               depth_axis * (sn / std::max(half_d, 1e-4)))
                                  .normalized();
        if (along < 0) v.normal_in_segment = (v.normal_in_segment - axis * along * 2).normalized();
        if (along > 1) v.normal_in_segment = (v.normal_in_segment + axis * (along - 1) * 2).normalized();
        // Skinning: the proximal part blends towards the parent.
        const bool blend = segment != Segment::kLowerTrunk && !IsFoot(segment) &&
                           segment != Segment::kHead;
        v.weight = blend ? static_cast<float>(0.5 + 0.5 * std::clamp(along / 0.3, 0.0, 1.0)) : 1.0f;
        v.in_parent = g.joint_in_parent + v.in_segment;  // all frames are parallel at rest
        rest_.push_back(v);
        albedo_.push_back(Albedo(outfit, segment, along, theta, v.in_segment));
      }
    }
    for (int r = 0; r < kRings; ++r) {
      for (int k = 0; k < kSides; ++k) {
        const int a = first + r * kSides + k;
        const int b = first + r * kSides + (k + 1) % kSides;
        const int c = a + kSides;
        const int d = b + kSides;
        triangles_.emplace_back(a, b, d);
        triangles_.emplace_back(a, d, c);
      }
    }
  }
}

void BodyMesh::Pose(const SegmentPoses& world_from_segment, std::vector<Eigen::Vector3f>* positions,
                    std::vector<Eigen::Vector3f>* normals) const {
  positions->resize(rest_.size());
  normals->resize(rest_.size());
  for (size_t i = 0; i < rest_.size(); ++i) {
    const Vertex& v = rest_[i];
    const Rigid3d& own = world_from_segment[static_cast<int>(v.segment)];
    Eigen::Vector3d p = own * v.in_segment;
    Eigen::Vector3d n = own.rotation * v.normal_in_segment;
    if (v.weight < 1.0f) {
      const Rigid3d& parent = world_from_segment[static_cast<int>(v.parent)];
      const double w = v.weight;
      p = w * p + (1 - w) * (parent * v.in_parent);
      n = (w * n + (1 - w) * (parent.rotation * v.normal_in_segment)).normalized();
    }
    (*positions)[i] = p.cast<float>();
    (*normals)[i] = n.cast<float>();
  }
}

}  // namespace takeoff::synth
