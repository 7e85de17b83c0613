#pragma once

// `takeoff synth`: a synthetic clip with exact ground truth.
//
// Writes DIR/clip.mp4 (H.264), DIR/camera.json, DIR/truth.json
// ("takeoff-truth", docs/formats.md) and DIR/masks/NNNN.png (the true
// silhouette of every frame). Everything varies with the seed: the athlete's
// stature, sex, build and clothes, the camera's height, pitch, roll, focal
// length and distance, the room's textures, the light, the noise, and the
// jump's take-off speed, angle, rotation, split and arm action.
//
// The picture is rendered from BodyMesh (a skinned mesh, not the tracker's
// clone-body-model) in a room with a textured floor and back wall, a
// directional light with a cast shadow on the floor, motion blur from
// sub-frame accumulation and sensor noise, then compressed by libx264.

#include <optional>
#include <string>

#include "takeoff/io/names.h"

namespace takeoff::synth {

// Which way the camera sees the athlete.
enum class View { kSide, kOblique, kFront };

// What to render; unset optional fields are drawn from the seed.
struct ClipOptions {
  io::Skill skill = io::Skill::kStraightJump;
  uint32_t seed = 1;
  int width = 320;
  int height = 240;
  double fps = 30.0;
  std::optional<double> athlete_height_m;  // 1.20 .. 1.95 when drawn
  std::optional<io::Sex> sex;
  View view = View::kSide;
  int blur_samples = 3;  // sub-frames averaged per frame (1 = no motion blur)
  int crf = 20;          // x264 quality
  bool write_masks = true;
  // Only truth.json and camera.json: no video, no masks (for training sets;
  // the truth is the same as with the picture, seed for seed).
  bool truth_only = false;
  // Real motion instead of authored: a BVH file (CMU joint names) and the
  // frames to use. The athlete then has the actor's proportions, `skill`
  // only labels the truth (kUnknown allowed), and athlete_height_m must be unset.
  std::string bvh_path;
  int bvh_from = 1;   // CMU files start with a T-pose at frame 0
  int bvh_to = -1;    // inclusive; -1 = last
  // Throws InvalidOptions naming the field.
  void Check() const;
};

// What was written.
struct ClipSummary {
  int frames = 0;
  double duration_s = 0;
  double render_seconds = 0;  // wall time spent rendering (not encoding)
  std::string message;
};

// Renders the clip into `out_dir` (created if needed). Throws takeoff::Error
// on a bad option or an unwritable folder; files appear atomically.
ClipSummary WriteClip(const ClipOptions& options, const std::string& out_dir);

// Parses "side", "oblique" or "front".
std::optional<View> ParseView(const std::string& name);

}  // namespace takeoff::synth
