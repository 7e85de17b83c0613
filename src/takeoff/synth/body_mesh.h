#pragma once

// The synthetic athlete: a smooth triangle mesh skinned to the skeleton,
// with clothing regions, stripes, hair and shoes. It is deliberately NOT the
// tracker's clone-body-model: tubes with muscle bulges and rounded ends,
// blended into the parent segment near each joint (linear blend skinning),
// coloured per vertex.

#include <array>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/kinematics.h"
#include "takeoff/body/skeleton.h"

namespace takeoff::synth {

// Colours and cut of the athlete's clothes (linear BGR, 0..1).
struct Outfit {
  Eigen::Vector3f skin{0.45f, 0.55f, 0.75f};
  Eigen::Vector3f top{0.2f, 0.2f, 0.7f};
  Eigen::Vector3f top_stripe{0.9f, 0.9f, 0.9f};
  Eigen::Vector3f bottom{0.15f, 0.15f, 0.15f};
  Eigen::Vector3f hair{0.1f, 0.12f, 0.15f};
  Eigen::Vector3f shoes{0.9f, 0.9f, 0.9f};
  bool long_sleeves = false;
  bool long_legs = false;     // leggings down to the ankle, else shorts
  double stripe_period = 0.0; // metres along the trunk, 0 = no stripes
  double build = 1.0;         // girth scale: 0.85 slim .. 1.2 broad
};

// Draws an outfit and build from the seed; `low_contrast_with` (the wall
// colour) is matched by the top with some probability.
Outfit SampleOutfit(std::mt19937* rng, const Eigen::Vector3f& low_contrast_with);

// A skinned mesh: vertices attached to one segment, optionally blended with
// its parent near the joint.
class BodyMesh {
 public:
  // Shapes from DefaultSegmentShapes(skeleton), girth scaled by outfit.build.
  BodyMesh(const Skeleton& skeleton, const Outfit& outfit);

  // World positions and normals of every vertex for a pose (buffers reused).
  void Pose(const SegmentPoses& world_from_segment, std::vector<Eigen::Vector3f>* positions,
            std::vector<Eigen::Vector3f>* normals) const;

  const std::vector<Eigen::Vector3i>& triangles() const { return triangles_; }
  const std::vector<Eigen::Vector3f>& albedo() const { return albedo_; }
  int num_vertices() const { return static_cast<int>(rest_.size()); }

 private:
  struct Vertex {
    Segment segment;
    Segment parent;
    float weight = 1.0f;              // weight of `segment`; 1 - weight goes to `parent`
    Eigen::Vector3d in_segment;       // rest position in the segment's frame
    Eigen::Vector3d normal_in_segment;
    Eigen::Vector3d in_parent;        // the same rest point in the parent's frame
  };
  std::vector<Vertex> rest_;
  std::vector<Eigen::Vector3f> albedo_;
  std::vector<Eigen::Vector3i> triangles_;
};

}  // namespace takeoff::synth
