#pragma once

// BVH (Biovision Hierarchy) of the skeleton motion, for Blender and other
// animation tools; io/bvh.h reads it back.
//
// The hierarchy has one joint per keypoint of docs/formats.md, named as
// there, plus two helper joints with zero offset that let the trunk and the
// head turn on their own: `spine` (at the pelvis, parent of the neck) and
// `skull` (at the neck, parent of the head). The root (pelvis) has
// Xposition Yposition Zposition Zrotation Xrotation Yrotation, every other
// joint Zrotation Xrotation Yrotation; the leaves (toes, wrists, head) carry
// an End Site. Units: metres and degrees. Frame: Y up, the athlete's rest
// pose faces +Z with the left side towards +X; coordinates are those of the
// .trc export (X = world x, Y = world z, Z = -world y).
//
// Bone lengths are the median over the usable frames; each frame's
// rotations point every bone exactly at its child keypoint, so a pose whose
// bone lengths are those medians (exact truth, a tracker's rigid body) is
// reproduced to rounding. BVH has no notion of a missing frame: a frame
// without a usable pose repeats the nearest earlier usable pose (the first
// usable one before it), and the caller's .trc and CSV mark it missing.

#include <string>

#include "takeoff/io/analysis_file.h"

namespace takeoff::report {

// Joint names of the exported hierarchy, parents before children.
std::vector<std::string> BvhExportJointNames();

// The BVH text of the analysis. Throws InputError when no frame has a
// usable pose or the analysis has no fps.
std::string BvhText(const io::AnalysisFile& analysis);

// Writes the BVH atomically.
void WriteBvh(const std::string& path, const io::AnalysisFile& analysis);

}  // namespace takeoff::report
