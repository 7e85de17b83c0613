#include "takeoff/report/overlay.h"

#include "takeoff/report/text_format.h"
#include "takeoff/track/camera_setup.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <string>

#include "takeoff/core/error.h"
#include "takeoff/report/analysis_series.h"

namespace takeoff::report {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr int kShift = 4;  // fractional bits of drawing coordinates
constexpr double kShiftScale = 1 << kShift;

const cv::Scalar kLeft(255, 170, 40);     // BGR: blue, the athlete's left
const cv::Scalar kRight(40, 130, 255);    // orange, the right
const cv::Scalar kCentre(90, 220, 90);    // green, trunk and head
const cv::Scalar kUnsure(170, 170, 170);  // grey, low confidence
const cv::Scalar kCom(0, 230, 255);       // yellow
const cv::Scalar kAxis(255, 60, 230);     // magenta
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kPanel(40, 34, 30);
const cv::Scalar kLost(40, 40, 230);

enum class Side { kLeft, kRight, kCentre };

struct Limb {
  Keypoint a;
  Keypoint b;
  double radius_m;
  Side side;
};

// The capsules of the drawn body.
constexpr std::array<Limb, 14> kLimbs = {{
    {Keypoint::kPelvis, Keypoint::kNeck, 0.11, Side::kCentre},
    {Keypoint::kLeftHip, Keypoint::kRightHip, 0.07, Side::kCentre},
    {Keypoint::kLeftShoulder, Keypoint::kRightShoulder, 0.055, Side::kCentre},
    {Keypoint::kNeck, Keypoint::kHead, 0.05, Side::kCentre},
    {Keypoint::kLeftHip, Keypoint::kLeftKnee, 0.07, Side::kLeft},
    {Keypoint::kLeftKnee, Keypoint::kLeftAnkle, 0.05, Side::kLeft},
    {Keypoint::kLeftAnkle, Keypoint::kLeftToe, 0.035, Side::kLeft},
    {Keypoint::kRightHip, Keypoint::kRightKnee, 0.07, Side::kRight},
    {Keypoint::kRightKnee, Keypoint::kRightAnkle, 0.05, Side::kRight},
    {Keypoint::kRightAnkle, Keypoint::kRightToe, 0.035, Side::kRight},
    {Keypoint::kLeftShoulder, Keypoint::kLeftElbow, 0.045, Side::kLeft},
    {Keypoint::kLeftElbow, Keypoint::kLeftWrist, 0.035, Side::kLeft},
    {Keypoint::kRightShoulder, Keypoint::kRightElbow, 0.045, Side::kRight},
    {Keypoint::kRightElbow, Keypoint::kRightWrist, 0.035, Side::kRight},
}};
constexpr double kHeadRadiusM = 0.10;

cv::Scalar SideColour(Side side) {
  return side == Side::kLeft ? kLeft : side == Side::kRight ? kRight : kCentre;
}

cv::Scalar PhaseColour(io::Phase phase) {
  switch (phase) {
    case io::Phase::kStand:
      return {180, 180, 180};
    case io::Phase::kApproach:
      return {200, 160, 90};
    case io::Phase::kCrouch:
      return {60, 180, 240};
    case io::Phase::kTakeoff:
      return {40, 120, 255};
    case io::Phase::kFlight:
      return {80, 220, 80};
    case io::Phase::kLanding:
      return {230, 120, 200};
    case io::Phase::kOther:
      break;
  }
  return {150, 150, 150};
}

// formats.md pixel -> OpenCV fixed-point drawing coordinate.
cv::Point Fixed(const Vector2d& pixel) {
  return {static_cast<int>(std::lround((pixel.x() - 0.5) * kShiftScale)),
          static_cast<int>(std::lround((pixel.y() - 0.5) * kShiftScale))};
}

int FixedLength(double px) { return std::max(1, static_cast<int>(std::lround(px * kShiftScale))); }

double Angle(const io::FrameRecord& record, const char* name) {
  const auto it = record.joint_angles_deg.find(name);
  return it == record.joint_angles_deg.end() ? std::nan("") : it->second;
}

// Text whose cap height is `height_px`, top-left corner at `top_left`.
void Text(cv::Mat* image, const std::string& text, cv::Point top_left, double height_px,
          const cv::Scalar& colour, bool shadow = true) {
  const double scale = height_px / 22.0;
  const int thickness = std::max(1, static_cast<int>(std::lround(height_px / 11.0)));
  const cv::Point origin(top_left.x, top_left.y + static_cast<int>(std::lround(height_px)));
  if (shadow) {
    cv::putText(*image, text, origin + cv::Point(1, 1), cv::FONT_HERSHEY_SIMPLEX, scale, kBlack,
                thickness + 1, cv::LINE_AA);
  }
  cv::putText(*image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness,
              cv::LINE_AA);
}

// Darkens a rectangle so text on it reads over any picture.
void Shade(cv::Mat* image, cv::Rect rect, double alpha = 0.55) {
  rect &= cv::Rect(0, 0, image->cols, image->rows);
  if (rect.empty()) return;
  cv::Mat roi = (*image)(rect);
  roi.convertTo(roi, -1, 1.0 - alpha, 0.0);
}

}  // namespace

void OverlayOptions::Check() const {
  CheckOption(min_output_height >= 1 && min_output_height <= 4320, "min_output_height",
              min_output_height, "1 <= min_output_height <= 4320");
  CheckOption(panel_width >= 0.2 && panel_width <= 2.0, "panel_width", panel_width,
              "0.2 <= panel_width <= 2");
  CheckOption(trace_seconds > 0.0 && trace_seconds <= 60.0, "trace_seconds", trace_seconds,
              "0 < trace_seconds <= 60");
  CheckOption(min_confidence >= 0.0 && min_confidence <= 1.0, "min_confidence", min_confidence,
              "0 <= min_confidence <= 1");
  CheckOption(body_alpha >= 0.0 && body_alpha <= 1.0, "body_alpha", body_alpha,
              "0 <= body_alpha <= 1");
}

Camera CameraOf(const io::CameraFile& file) {
  if (!file.pose) {
    throw InputError("the analysis' camera has no pose (camera.pose); give --camera camera.json");
  }
  return track::CameraOf(file);
}

OverlayRenderer::OverlayRenderer(const Camera& camera, int video_width, int video_height,
                                 double fps, const OverlayOptions& options)
    : camera_(camera),
      options_(options),
      fps_(fps),
      video_width_(video_width),
      video_height_(video_height) {
  options_.Check();
  CheckOption(video_width > 0 && video_height > 0, "video_height", video_height,
              "video width and height > 0");
  CheckOption(fps > 0.0 && std::isfinite(fps), "fps", fps, "fps > 0");
  scale_ = std::max(1, (options_.min_output_height + video_height - 1) / video_height);
  view_width_ = video_width * scale_;
  output_height_ = video_height * scale_;
  const int panel = static_cast<int>(std::lround(options_.panel_width * output_height_));
  output_width_ = view_width_ + panel;
  pixel_scale_ = static_cast<double>(view_width_) / camera_.intrinsics().image_width;
  unit_px_ = output_height_ / 100.0;
  trace_.resize(static_cast<size_t>(std::ceil(options_.trace_seconds * fps)) + 1);
}

void OverlayRenderer::Reset() {
  trace_next_ = 0;
  trace_count_ = 0;
  last_frame_ = -1;
}

const OverlayRenderer::TracePoint& OverlayRenderer::TraceAt(int age) const {
  const int n = static_cast<int>(trace_.size());
  return trace_[static_cast<size_t>(((trace_next_ - 1 - age) % n + n) % n)];
}

std::optional<Vector2d> OverlayRenderer::ToOutput(const Vector3d& point_in_world,
                                                  double* depth) const {
  const Vector3d in_cam = camera_.cam_from_world() * point_in_world;
  if (depth != nullptr) *depth = in_cam.z();
  const std::optional<Vector2d> pixel = camera_.ProjectFromCamera(in_cam);
  if (!pixel || !pixel->allFinite()) return std::nullopt;
  return *pixel * pixel_scale_;
}

void OverlayRenderer::DrawBody(const io::FrameRecord& record, bool unsure, cv::Mat* view) {
  const io::Keypoints3d& kp = *record.keypoints_3d;
  struct Capsule {
    Vector2d a, b;
    double ra, rb, depth;
    cv::Scalar colour;
  };
  std::array<Capsule, kLimbs.size() + 1> capsules;
  int count = 0;
  const double focal = camera_.intrinsics().fx * pixel_scale_;
  for (const Limb& limb : kLimbs) {
    double za = 0.0, zb = 0.0;
    const auto a = ToOutput(kp[static_cast<int>(limb.a)], &za);
    const auto b = ToOutput(kp[static_cast<int>(limb.b)], &zb);
    if (!a || !b) continue;
    capsules[count++] = {*a,
                         *b,
                         focal * limb.radius_m / za,
                         focal * limb.radius_m / zb,
                         0.5 * (za + zb),
                         unsure ? kUnsure : SideColour(limb.side)};
  }
  double zh = 0.0;
  if (const auto head = ToOutput(kp[static_cast<int>(Keypoint::kHead)], &zh)) {
    const double r = focal * kHeadRadiusM / zh;
    capsules[count++] = {*head, *head, r, r, zh, unsure ? kUnsure : kCentre};
  }
  std::sort(capsules.begin(), capsules.begin() + count,
            [](const Capsule& x, const Capsule& y) { return x.depth > y.depth; });

  view->copyTo(layer_);
  const int outline = std::max(1, static_cast<int>(std::lround(unit_px_ * 0.25)));
  for (int i = 0; i < count; ++i) {
    const Capsule& c = capsules[i];
    const Vector2d d = c.b - c.a;
    if (d.norm() > 1e-6) {
      const Vector2d n = Vector2d(-d.y(), d.x()).normalized();
      const std::array<cv::Point, 4> quad = {Fixed(c.a + n * c.ra), Fixed(c.b + n * c.rb),
                                             Fixed(c.b - n * c.rb), Fixed(c.a - n * c.ra)};
      cv::fillConvexPoly(layer_, quad.data(), 4, c.colour, cv::LINE_AA, kShift);
    }
    cv::circle(layer_, Fixed(c.a), FixedLength(c.ra), c.colour, cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(layer_, Fixed(c.b), FixedLength(c.rb), c.colour, cv::FILLED, cv::LINE_AA, kShift);
  }
  cv::addWeighted(layer_, options_.body_alpha, *view, 1.0 - options_.body_alpha, 0.0, *view);
  // Bone centre lines and joints, opaque, so the pose reads at any size.
  for (int i = 0; i < count; ++i) {
    const Capsule& c = capsules[i];
    cv::line(*view, Fixed(c.a), Fixed(c.b), kBlack, outline + 1, cv::LINE_AA, kShift);
    cv::line(*view, Fixed(c.a), Fixed(c.b), c.colour, outline, cv::LINE_AA, kShift);
  }
}

void OverlayRenderer::DrawAxisAndCom(const io::FrameRecord& record, cv::Mat* view) {
  const int thick = std::max(1, static_cast<int>(std::lround(unit_px_ * 0.45)));
  // The COM trail: the frames of the trace, oldest first.
  for (int age = trace_count_ - 1; age > 0; --age) {
    const TracePoint& from = TraceAt(age);
    const TracePoint& to = TraceAt(age - 1);
    if (!from.valid || !to.valid) continue;
    cv::line(*view, Fixed(from.com_px), Fixed(to.com_px), kCom, thick, cv::LINE_AA, kShift);
  }
  if (record.principal_axis && record.com) {
    const Vector3d axis = record.principal_axis->normalized();
    const auto top = ToOutput(*record.com + 0.9 * axis, nullptr);
    const auto bottom = ToOutput(*record.com - 0.9 * axis, nullptr);
    if (top && bottom) {
      cv::line(*view, Fixed(*bottom), Fixed(*top), kBlack, thick + 2, cv::LINE_AA, kShift);
      cv::line(*view, Fixed(*bottom), Fixed(*top), kAxis, thick, cv::LINE_AA, kShift);
    }
  }
  if (record.com) {
    if (const auto com = ToOutput(*record.com, nullptr)) {
      cv::circle(*view, Fixed(*com), FixedLength(unit_px_ * 1.4), kBlack, cv::FILLED, cv::LINE_AA,
                 kShift);
      cv::circle(*view, Fixed(*com), FixedLength(unit_px_ * 1.0), kCom, cv::FILLED, cv::LINE_AA,
                 kShift);
    }
  }
}

void OverlayRenderer::DrawNumbers(const io::FrameRecord* record, const io::JumpRecord* jump,
                                  int64_t frame_index, cv::Mat* view) {
  const double text = unit_px_ * 3.2;
  const double line = unit_px_ * 5.2;
  const int margin = static_cast<int>(std::lround(unit_px_ * 1.5));
  std::vector<std::pair<std::string, cv::Scalar>> lines;
  const bool usable = record != nullptr && UsablePose(*record);
  const io::Phase phase = record ? record->phase : io::Phase::kOther;
  lines.emplace_back(std::string("phase ") + std::string(io::PhaseName(phase)), PhaseColour(phase));
  const bool after_takeoff = jump != nullptr && frame_index >= jump->takeoff_frame;
  lines.emplace_back(after_takeoff ? FormatNumber("height %.2f m", jump->height_m) : "height -", kWhite);
  const double split = usable ? Angle(*record, "split_angle") : std::nan("");
  lines.emplace_back(std::isfinite(split) ? FormatNumber("split %.0f deg", split) : "split -", kWhite);
  lines.emplace_back(usable ? FormatNumber("COM %.2f m", record->com->z()) : "COM -", kCom);
  if (usable && record->principal_axis) {
    const double tilt = std::acos(std::clamp(record->principal_axis->normalized().z(), -1.0, 1.0));
    lines.emplace_back(FormatNumber("axis %.0f deg", tilt * kDegPerRad), kAxis);
  } else {
    lines.emplace_back("axis -", kAxis);
  }
  if (after_takeoff) {
    lines.emplace_back(FormatNumber("take-off %.0f deg", jump->takeoff_angle_deg) +
                           FormatNumber(" %.1f m/s", jump->takeoff_speed_mps),
                       kWhite);
  }
  const int width = static_cast<int>(std::lround(unit_px_ * 47));
  Shade(view, cv::Rect(0, 0, width, static_cast<int>(margin * 2 + line * lines.size())));
  for (size_t i = 0; i < lines.size(); ++i) {
    Text(view, lines[i].first, cv::Point(margin, margin + static_cast<int>(line * i)), text,
         lines[i].second);
  }
  // Frame, time and tracking state along the bottom.
  std::string status = "frame " + std::to_string(frame_index) +
                       FormatNumber("  %.2f s", static_cast<double>(frame_index) / fps_);
  cv::Scalar colour = kWhite;
  if (!usable) {
    status += "  LOST: no pose";
    colour = kLost;
  } else if (record->confidence < options_.min_confidence) {
    status += FormatNumber("  unsure (%.0f %%)", record->confidence * 100.0);
    colour = kUnsure;
  }
  const int bottom = view->rows - margin - static_cast<int>(text);
  Shade(view, cv::Rect(0, bottom - margin, view->cols, view->rows - bottom + margin));
  Text(view, status, cv::Point(margin, bottom), text, colour);
}

void OverlayRenderer::DrawAxisTile(const io::FrameRecord* record, cv::Mat* tile) {
  const double text = unit_px_ * 2.6;
  Text(tile, "principal axis", cv::Point(static_cast<int>(unit_px_), static_cast<int>(unit_px_)),
       text, kWhite, false);
  const double radius = tile->rows * 0.32;
  const Vector2d centre(tile->cols * 0.3, tile->rows * 0.58);
  const int thick = std::max(1, static_cast<int>(std::lround(unit_px_ * 0.4)));
  cv::circle(*tile, Fixed(centre), FixedLength(radius), {110, 110, 110}, thick, cv::LINE_AA,
             kShift);
  cv::line(*tile, Fixed(centre - Vector2d(0, radius)), Fixed(centre + Vector2d(0, radius)),
           {110, 110, 110}, 1, cv::LINE_AA, kShift);
  if (record == nullptr || !UsablePose(*record) || !record->principal_axis) {
    Text(tile, "no pose",
         cv::Point(static_cast<int>(tile->cols * 0.58), static_cast<int>(centre.y())), text, kLost,
         false);
    return;
  }
  // The axis as the picture shows it: the projected direction at the COM.
  const Vector3d axis = record->principal_axis->normalized();
  const auto a = ToOutput(*record->com, nullptr);
  const auto b = ToOutput(*record->com + 0.5 * axis, nullptr);
  if (a && b && (*b - *a).norm() > 1e-6) {
    const Vector2d dir = (*b - *a).normalized();
    cv::line(*tile, Fixed(centre - dir * radius), Fixed(centre + dir * radius), kAxis, thick + 1,
             cv::LINE_AA, kShift);
    cv::circle(*tile, Fixed(centre + dir * radius), FixedLength(unit_px_ * 0.9), kAxis, cv::FILLED,
               cv::LINE_AA, kShift);
  }
  const double tilt = std::acos(std::clamp(axis.z(), -1.0, 1.0)) * kDegPerRad;
  const double alpha = std::atan2(-axis.y(), axis.z()) * kDegPerRad;
  const double beta = std::asin(std::clamp(axis.x(), -1.0, 1.0)) * kDegPerRad;
  const int x = static_cast<int>(tile->cols * 0.6);
  Text(tile, FormatNumber("tilt %.0f", tilt), cv::Point(x, static_cast<int>(tile->rows * 0.3)), text,
       kAxis, false);
  Text(tile, FormatNumber("a %.0f", alpha), cv::Point(x, static_cast<int>(tile->rows * 0.52)), text,
       kWhite, false);
  Text(tile, FormatNumber("b %.0f", beta), cv::Point(x, static_cast<int>(tile->rows * 0.74)), text,
       kWhite, false);
}

void OverlayRenderer::DrawBodyFrameTile(const io::FrameRecord* record, cv::Mat* tile) {
  const double text = unit_px_ * 2.6;
  Text(tile, "body frame, axis upright",
       cv::Point(static_cast<int>(unit_px_), static_cast<int>(unit_px_)), text, kWhite, false);
  if (record == nullptr || !UsablePose(*record) || !record->principal_axis) {
    Text(tile, "no pose", cv::Point(static_cast<int>(tile->cols * 0.35), tile->rows / 2), text,
         kLost, false);
    return;
  }
  const io::Keypoints3d& kp = *record->keypoints_3d;
  // z: the principal axis; y: the hip line (to the left) made orthogonal; x = y × z, forward.
  const Vector3d z = record->principal_axis->normalized();
  Vector3d y = kp[static_cast<int>(Keypoint::kLeftHip)] - kp[static_cast<int>(Keypoint::kRightHip)];
  y -= y.dot(z) * z;
  if (y.norm() < 1e-6) return;
  y.normalize();
  const Vector3d x = y.cross(z);
  const double metres = tile->rows * 0.8 / 2.1;  // pixels per metre: 2.1 m fill 80 % of the tile
  const Vector2d origin(tile->cols * 0.5, tile->rows * 0.56);
  const auto place = [&](const Vector3d& p) {
    const Vector3d d = p - *record->com;
    return Vector2d(origin.x() + metres * d.dot(x), origin.y() - metres * d.dot(z));
  };
  const int thick = std::max(1, static_cast<int>(std::lround(unit_px_ * 0.6)));
  cv::line(*tile, Fixed(origin - Vector2d(0, tile->rows * 0.42)),
           Fixed(origin + Vector2d(0, tile->rows * 0.42)), kAxis, 1, cv::LINE_AA, kShift);
  for (const Limb& limb : kLimbs) {
    cv::line(*tile, Fixed(place(kp[static_cast<int>(limb.a)])),
             Fixed(place(kp[static_cast<int>(limb.b)])), SideColour(limb.side), thick, cv::LINE_AA,
             kShift);
  }
  cv::circle(*tile, Fixed(place(kp[static_cast<int>(Keypoint::kHead)])),
             FixedLength(metres * kHeadRadiusM), kCentre, thick, cv::LINE_AA, kShift);
  cv::circle(*tile, Fixed(origin), FixedLength(unit_px_ * 0.9), kCom, cv::FILLED, cv::LINE_AA,
             kShift);
}

void OverlayRenderer::DrawTraceTile(cv::Mat* tile) {
  const double text = unit_px_ * 2.3;
  Text(tile, "motion vector", cv::Point(static_cast<int>(unit_px_), static_cast<int>(unit_px_)),
       text * 1.1, kWhite, false);
  struct Channel {
    const char* label;
    double lo, hi;
    double TracePoint::*value;
    cv::Scalar colour;
    const char* format;
  };
  const std::array<Channel, 4> channels = {{
      {"COM", 0.0, 2.5, &TracePoint::com_z_m, kCom, "COM %.2f m"},
      {"knee", 0.0, 180.0, &TracePoint::knee_deg, {90, 220, 90}, "knee %.0f"},
      {"hip", -60.0, 180.0, &TracePoint::hip_deg, {40, 130, 255}, "hip %.0f"},
      {"tilt", 0.0, 180.0, &TracePoint::tilt_deg, kAxis, "tilt %.0f"},
  }};
  const cv::Rect plot(static_cast<int>(unit_px_), static_cast<int>(unit_px_ * 5),
                      static_cast<int>(tile->cols * 0.62),
                      tile->rows - static_cast<int>(unit_px_ * 6));
  cv::rectangle(*tile, plot, {90, 90, 90}, 1);
  const int span = static_cast<int>(trace_.size()) - 1;
  const int thick = std::max(1, static_cast<int>(std::lround(unit_px_ * 0.35)));
  for (size_t c = 0; c < channels.size(); ++c) {
    const Channel& ch = channels[c];
    const auto place = [&](int age, double v) {
      const double t = std::clamp((v - ch.lo) / (ch.hi - ch.lo), 0.0, 1.0);
      return Vector2d(plot.x + plot.width * (1.0 - static_cast<double>(age) / span) + 0.5,
                      plot.y + plot.height * (1.0 - t) + 0.5);
    };
    for (int age = trace_count_ - 1; age > 0; --age) {
      const TracePoint& from = TraceAt(age);
      const TracePoint& to = TraceAt(age - 1);
      const double v0 = from.*ch.value, v1 = to.*ch.value;
      if (!from.valid || !to.valid || !std::isfinite(v0) || !std::isfinite(v1)) continue;
      cv::line(*tile, Fixed(place(age, v0)), Fixed(place(age - 1, v1)), ch.colour, thick,
               cv::LINE_AA, kShift);
    }
    const bool now = trace_count_ > 0 && TraceAt(0).valid && std::isfinite(TraceAt(0).*ch.value);
    const std::string label =
        now ? FormatNumber(ch.format, TraceAt(0).*ch.value) : std::string(ch.label) + " -";
    Text(tile, label,
         cv::Point(plot.x + plot.width + static_cast<int>(unit_px_),
                   plot.y + static_cast<int>(c * plot.height / channels.size())),
         text, ch.colour, false);
  }
}

void OverlayRenderer::DrawSkillTile(const io::FrameRecord* record, const io::JumpRecord* jump,
                                    int jump_number, cv::Mat* tile) {
  const double text = unit_px_ * 2.6;
  const int x = static_cast<int>(unit_px_);
  Text(tile, "skill", cv::Point(x, x), text, kWhite, false);
  if (jump == nullptr) {
    Text(tile, "no jump", cv::Point(x, static_cast<int>(tile->rows * 0.35)), text * 1.3,
         {170, 170, 170}, false);
  } else {
    Text(tile, Pretty(io::SkillName(jump->skill)), cv::Point(x, static_cast<int>(tile->rows * 0.3)),
         text * 1.4, {80, 230, 255}, false);
    Text(tile, FormatNumber("confidence %.0f %%", jump->skill_confidence * 100.0),
         cv::Point(x, static_cast<int>(tile->rows * 0.58)), text, kWhite, false);
    Text(tile, "jump " + std::to_string(jump_number),
         cv::Point(x, static_cast<int>(tile->rows * 0.78)), text, kWhite, false);
  }
  const io::Phase phase = record ? record->phase : io::Phase::kOther;
  Text(tile, std::string(io::PhaseName(phase)),
       cv::Point(static_cast<int>(tile->cols * 0.6), static_cast<int>(tile->rows * 0.78)), text,
       PhaseColour(phase), false);
}

void OverlayRenderer::Draw(int64_t frame_index, const cv::Mat& video_frame,
                           const io::FrameRecord* record, const io::JumpRecord* jump,
                           int jump_number, cv::Mat* out) {
  if (video_frame.type() != CV_8UC3 || video_frame.cols != video_width_ ||
      video_frame.rows != video_height_) {
    throw InputError("overlay: video frame " + std::to_string(frame_index) + " is " +
                     std::to_string(video_frame.cols) + "x" + std::to_string(video_frame.rows) +
                     ", expected " + std::to_string(video_width_) + "x" +
                     std::to_string(video_height_) + " BGR");
  }
  if (frame_index <= last_frame_) Reset();
  // Frames skipped since the last call break the trail.
  for (int64_t k = last_frame_ + 1; last_frame_ >= 0 && k < frame_index; ++k) {
    trace_[static_cast<size_t>(trace_next_)] = TracePoint{};
    trace_next_ = (trace_next_ + 1) % static_cast<int>(trace_.size());
    trace_count_ = std::min(trace_count_ + 1, static_cast<int>(trace_.size()));
  }
  last_frame_ = frame_index;

  const bool usable = record != nullptr && UsablePose(*record);
  TracePoint point;
  if (usable) {
    const auto com = ToOutput(*record->com, nullptr);
    point.valid = com.has_value();
    if (com) point.com_px = *com;
    point.com_z_m = record->com->z();
    point.knee_deg = 0.5 * (Angle(*record, "l_knee_flexion") + Angle(*record, "r_knee_flexion"));
    point.hip_deg = 0.5 * (Angle(*record, "l_hip_flexion") + Angle(*record, "r_hip_flexion"));
    point.tilt_deg =
        record->principal_axis
            ? std::acos(std::clamp(record->principal_axis->normalized().z(), -1.0, 1.0)) *
                  kDegPerRad
            : std::nan("");
  }
  trace_[static_cast<size_t>(trace_next_)] = point;
  trace_next_ = (trace_next_ + 1) % static_cast<int>(trace_.size());
  trace_count_ = std::min(trace_count_ + 1, static_cast<int>(trace_.size()));

  out->create(output_height_, output_width_, CV_8UC3);
  cv::Mat view = (*out)(cv::Rect(0, 0, view_width_, output_height_));
  if (scale_ == 1) {
    video_frame.copyTo(view);
  } else {
    cv::resize(video_frame, view, view.size(), 0, 0, cv::INTER_LINEAR);
  }
  if (usable) {
    DrawBody(*record, record->confidence < options_.min_confidence, &view);
    DrawAxisAndCom(*record, &view);
  }
  DrawNumbers(record, jump, frame_index, &view);

  const int panel_width = output_width_ - view_width_;
  cv::Mat panel = (*out)(cv::Rect(view_width_, 0, panel_width, output_height_));
  panel.setTo(kPanel);
  const int gap = std::max(1, static_cast<int>(std::lround(unit_px_ * 0.4)));
  for (int t = 0; t < 4; ++t) {
    const int top = t * output_height_ / 4;
    const int bottom = (t + 1) * output_height_ / 4;
    cv::Mat tile = panel(cv::Rect(gap, top + gap, panel_width - 2 * gap, bottom - top - 2 * gap));
    tile.setTo(cv::Scalar(20, 20, 20));
    switch (t) {
      case 0:
        DrawAxisTile(usable ? record : nullptr, &tile);
        break;
      case 1:
        DrawBodyFrameTile(usable ? record : nullptr, &tile);
        break;
      case 2:
        DrawTraceTile(&tile);
        break;
      default:
        DrawSkillTile(record, jump, jump_number, &tile);
        break;
    }
  }
}

}  // namespace takeoff::report
