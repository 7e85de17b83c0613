#pragma once

// The learned keypoint detector: MoveNet SinglePose (Google, Apache-2.0),
// lightning (192 px input) or thunder (256 px), converted to ONNX by
// tools/movenet/tfjs_to_onnx.py and run through OpenCV's DNN module
// (docs/cue.md).
//
// One call runs the network once on a square crop of the frame and returns
// both the 17 decoded COCO keypoints and the four dense heads, so a caller
// (the tracker) can score its own hypotheses against the heatmaps, which keep
// every candidate of a joint, not only the decoded maximum.
//
// Coordinates. Image points follow docs/formats.md: pixels, u right, v down,
// the centre of pixel (0,0) at (0.5, 0.5). A crop is the square
// [cx - side/2, cx + side/2] x [cy - side/2, cy + side/2] of the image,
// resampled bilinearly to S x S (parts outside the image are black). The
// heads live on an H x W grid of cells (H = W = S/4); MoveNet's normalised
// coordinate n = cell * coordinate_scale (about 1/H) maps linearly onto the
// crop: u = cx - side/2 + n_x * side. CellToImage / ImageToCell convert.
//
// Decoding is MoveNet's own, as the graph does it (in float32, with the
// graph's constants from movenet-*.decode.json): the person centre is the
// arg-max of the centre heatmap weighted towards the crop's centre; the
// regression head at that cell gives every keypoint's first guess; each
// keypoint heatmap, divided by (distance to that guess + 1.8 cells), is
// arg-maxed, and the offset head refines the cell; the score is the keypoint
// heatmap at the chosen cell.
//
// Not thread-safe: one detector per thread. The first Detect() allocates
// OpenCV's buffers; later calls of the same model reuse them. OpenCV's thread
// count (cv::setNumThreads) is process-wide; the detector does not change it.

#include <array>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "takeoff/core/keypoints.h"

namespace takeoff::cue {

// The 17 COCO keypoints, in MoveNet's output order.
enum class CocoKeypoint : int {
  kNose = 0,
  kLeftEye,
  kRightEye,
  kLeftEar,
  kRightEar,
  kLeftShoulder,
  kRightShoulder,
  kLeftElbow,
  kRightElbow,
  kLeftWrist,
  kRightWrist,
  kLeftHip,
  kRightHip,
  kLeftKnee,
  kRightKnee,
  kLeftAnkle,
  kRightAnkle,
};

// Number of COCO keypoints.
inline constexpr int kNumCocoKeypoints = 17;

// COCO names in CocoKeypoint order ("nose", "left_eye", ...).
extern const std::array<std::string_view, kNumCocoKeypoints> kCocoKeypointNames;

// Our keypoint (core/keypoints.h) at the same anatomical place, or nullopt:
// shoulders, elbows, wrists, hips, knees and ankles map one to one; the nose,
// eyes and ears have no counterpart (our head, neck, pelvis and toes are not
// COCO points; a caller may derive neck and pelvis from the midpoints).
std::optional<Keypoint> ToKeypoint(CocoKeypoint coco);

// The COCO keypoint at our keypoint, the inverse of ToKeypoint.
std::optional<CocoKeypoint> ToCocoKeypoint(Keypoint keypoint);

// The two MoveNet SinglePose models.
enum class MovenetModel { kLightning, kThunder };

// "movenet-lightning" or "movenet-thunder": the stem of the model's files.
std::string_view ModelName(MovenetModel model);

// Where scripts/setup_models.sh puts the models: $TAKEOFF_MODEL_DIR when set,
// else the repository's .cache/models.
std::filesystem::path DefaultModelDir();

// A square region of the image, in image pixels (formats.md convention).
struct SquareCrop {
  double centre_x = 0;  // u of the square's centre, pixels
  double centre_y = 0;  // v of the square's centre, pixels
  double side = 0;      // side length, pixels, > 0
};

// One decoded keypoint.
struct DetectedKeypoint {
  double x = 0;     // u, image pixels
  double y = 0;     // v, image pixels
  float score = 0;  // keypoint heatmap at the chosen cell, 0..1
};

// The network's four dense outputs for one crop, NCHW blobs [1, C, H, W] of
// CV_32F with H = W = S/4 cells, as the ONNX graph gives them.
struct Heads {
  cv::Mat heatmaps;  // [1,17,H,W] sigmoid keypoint heatmaps, COCO order, 0..1
  cv::Mat centre;    // [1,1,H,W] sigmoid person-centre heatmap, 0..1
  cv::Mat
      regression;   // [1,34,H,W] channel 2k: dy, 2k+1: dx of keypoint k from a centre cell, cells
  cv::Mat offsets;  // [1,34,H,W] channel 2k: dy, 2k+1: dx of keypoint k inside its cell, cells

  // Value of channel `c` of `blob` at cell (row, col); no bounds check in Release.
  static float At(const cv::Mat& blob, int c, int row, int col) {
    return blob.ptr<float>(0, c)[row * blob.size[3] + col];
  }
};

// What one Detect() found.
struct Detection {
  SquareCrop crop;                                            // the crop it ran on
  std::array<DetectedKeypoint, kNumCocoKeypoints> keypoints;  // COCO order
  int centre_row = 0;  // the person-centre cell the decoding chose
  int centre_col = 0;
  float centre_score = 0;  // the centre heatmap there (unweighted), 0..1: is a person there
  float mean_score = 0;    // mean keypoint score, 0..1
  Heads heads;             // the dense outputs (owned by the detector, reused next call)
};

// Runs MoveNet on square crops of BGR frames.
class KeypointDetector {
 public:
  struct Options {
    MovenetModel model = MovenetModel::kLightning;
    std::filesystem::path
        model_dir;       // folder of movenet-*.onnx / .decode.json; empty: DefaultModelDir()
    void Check() const;  // nothing to check today; kept for the Options convention
  };

  // Loads the model; throws InputError (naming the file and telling to run
  // scripts/setup_models.sh) when a file is missing or malformed.
  explicit KeypointDetector(const Options& options);
  ~KeypointDetector();
  KeypointDetector(const KeypointDetector&) = delete;
  KeypointDetector& operator=(const KeypointDetector&) = delete;

  // S: the network's input side, pixels (192 lightning, 256 thunder).
  int input_size() const { return input_size_; }
  // H = W = S/4: the heads' grid, cells.
  int heatmap_size() const { return heatmap_size_; }
  MovenetModel model() const { return options_.model; }

  // The network input for `crop` of `bgr` (CV_8UC3): RGB, S x S, CV_8UC3,
  // written into *rgb (reallocated only when its size or type differs).
  // Throws InputError on an empty or non-8-bit-colour image or side <= 0.
  void MakeInput(const cv::Mat& bgr, const SquareCrop& crop, cv::Mat* rgb) const;

  // Runs the network on `crop` of `bgr` (CV_8UC3) and decodes it. The result
  // (and its heads) stays valid until the next call.
  const Detection& Detect(const cv::Mat& bgr, const SquareCrop& crop);

  // The same on a ready input (RGB, S x S, CV_8UC3, as MakeInput writes it);
  // `crop` only maps the keypoints back to the image.
  const Detection& DetectInput(const cv::Mat& rgb, const SquareCrop& crop);

  // Decodes `heads` as MoveNet does into *detection (keypoints, centre);
  // allocates nothing. Exposed for the decode benchmark and tests.
  void Decode(const Heads& heads, const SquareCrop& crop, Detection* detection) const;

  // Image point of the (fractional) cell (row, col) of `crop`'s heads.
  cv::Point2d CellToImage(const SquareCrop& crop, double row, double col) const;
  // Fractional cell (x = col, y = row) of the image point `image_point` in `crop`'s heads.
  cv::Point2d ImageToCell(const SquareCrop& crop, const cv::Point2d& image_point) const;

  // Keypoint `coco`'s heatmap of `detection` at `image_point`, bilinear
  // between cells (cell (r, c) sits at CellToImage(crop, r, c)); 0 outside
  // the grid. For scoring a hypothesis against every candidate of a joint.
  float HeatmapAt(const Detection& detection, CocoKeypoint coco,
                  const cv::Point2d& image_point) const;

 private:
  Options options_;
  int input_size_ = 0;
  int heatmap_size_ = 0;
  float distance_offset_ = 0;         // graph's +1.8 cells (float16 value)
  float scale_y_ = 0, scale_x_ = 0;   // graph's normalised units per cell (float16 1/H)
  std::vector<float> centre_weight_;  // graph's centre weighting, H*W row-major
  struct Network;
  std::unique_ptr<Network> network_;  // the OpenCV net and its buffers
  cv::Mat rgb_;                       // Detect()'s input crop
  cv::Mat blob_;                      // [1,3,S,S] float network input
  std::vector<cv::Mat> outputs_;      // forward() outputs, reused
  Detection detection_;
};

}  // namespace takeoff::cue
