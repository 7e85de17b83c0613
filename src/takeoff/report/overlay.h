#pragma once

// The overlay video's picture, one frame at a time (offline for overlay.mp4,
// and per frame for a live window): the video frame with the projected body
// drawn as capsules through the analysis' camera, the centre of mass and its
// trail, the principal axis through the body and Figure 5's numbers (phase,
// height, split angle, COM height, axis tilt), and beside it a panel of the
// four tiles of Figure 4:
//   1. principal axis: its direction in the picture and its tilt from vertical;
//   2. body frame normalised to the vertical: the pose seen side-on in the
//      body's own frame, the principal axis upright;
//   3. motion-vector trace: COM height, knee and hip flexion, axis tilt over
//      the last seconds;
//   4. recognised skill and its confidence.
//
// Readable at any size: a video smaller than Options::min_output_height is
// scaled up by an integer factor, and every line width and text size is a
// fraction of the output height (320x240 gives 640x480 plus the panel, 1080p
// stays 1080 rows high).
//
// Draw() is causal: it uses the frame's own record and what earlier Draw()
// calls saw (the trail and the trace), never a later frame, so a live caller
// can draw each frame as it is tracked. Not thread-safe; buffers are
// allocated once, at the first frame.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "takeoff/geom/camera.h"
#include "takeoff/io/analysis_file.h"

namespace takeoff::report {

// How the overlay is laid out.
struct OverlayOptions {
  int min_output_height = 480;  // smaller videos are scaled up by an integer factor to reach it
  double panel_width = 0.5;     // width of the tile panel, as a fraction of the output height
  double trace_seconds = 3.0;   // span of the COM trail and the motion-vector trace, seconds
  double min_confidence = 0.5;  // tracked frames below this are drawn as unsure (grey)
  double body_alpha = 0.6;      // opacity of the body capsules, 0..1
  void Check() const;           // throws InvalidOptions naming the field
};

// The camera of an analysis (its pose must be present).
// Throws InputError when camera.pose is missing.
Camera CameraOf(const io::CameraFile& camera);

// Draws overlay frames. Cheap to construct.
class OverlayRenderer {
 public:
  // `camera`: the analysis' camera (its image size may differ from the
  // video's: pixels are scaled); video size in pixels; fps > 0.
  OverlayRenderer(const Camera& camera, int video_width, int video_height, double fps,
                  const OverlayOptions& options = {});

  // Size of the pictures Draw() makes.
  int output_width() const { return output_width_; }
  int output_height() const { return output_height_; }
  // Width of the video part (left of the tile panel).
  int view_width() const { return view_width_; }

  // Draws frame `frame_index`: `video_frame` (CV_8UC3, the video's size)
  // with `record` (null or not usable: drawn as lost), and `jump` (the jump
  // this frame belongs to, or null; its numbers are shown from its take-off
  // on) as jump number `jump_number` (1-based), into `out` (resized to the
  // output size, buffer reused). Call in frame order; a frame index that goes
  // back clears the trail.
  void Draw(int64_t frame_index, const cv::Mat& video_frame, const io::FrameRecord* record,
            const io::JumpRecord* jump, int jump_number, cv::Mat* out);

  // Forgets the trail and the trace.
  void Reset();

 private:
  // What the trail and the trace keep of one frame.
  struct TracePoint {
    bool valid = false;
    Eigen::Vector2d com_px = Eigen::Vector2d::Zero();  // output pixels (formats.md convention)
    double com_z_m = 0.0;
    double knee_deg = 0.0;  // mean of the two knee flexions
    double hip_deg = 0.0;   // mean of the two hip flexions
    double tilt_deg = 0.0;  // principal axis from vertical
  };

  std::optional<Eigen::Vector2d> ToOutput(const Eigen::Vector3d& point_in_world,
                                          double* depth) const;
  void DrawBody(const io::FrameRecord& record, bool unsure, cv::Mat* view);
  void DrawAxisAndCom(const io::FrameRecord& record, cv::Mat* view);
  void DrawNumbers(const io::FrameRecord* record, const io::JumpRecord* jump, int64_t frame_index,
                   cv::Mat* view);
  void DrawAxisTile(const io::FrameRecord* record, cv::Mat* tile);
  void DrawBodyFrameTile(const io::FrameRecord* record, cv::Mat* tile);
  void DrawTraceTile(cv::Mat* tile);
  void DrawSkillTile(const io::FrameRecord* record, const io::JumpRecord* jump, int jump_number,
                     cv::Mat* tile);
  const TracePoint& TraceAt(int age) const;  // age 0: newest

  Camera camera_;
  OverlayOptions options_;
  double fps_;
  int video_width_;
  int video_height_;
  int scale_;           // integer upscaling of the video
  double pixel_scale_;  // output pixels per camera pixel
  int output_width_;
  int output_height_;
  int view_width_;  // width of the (scaled) video part
  double unit_px_;  // 1/100 of the output height: the size of everything

  std::vector<TracePoint> trace_;  // ring buffer
  int trace_next_ = 0;
  int trace_count_ = 0;
  int64_t last_frame_ = -1;

  cv::Mat scaled_;  // the upscaled video frame
  cv::Mat layer_;   // the body layer before blending
};

}  // namespace takeoff::report
