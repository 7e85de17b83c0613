#pragma once

// A small z-buffered triangle rasteriser for the synthetic-clip renderer.
//
// Vertices arrive already projected: pixel position (u, v) in the
// formats.md convention (the centre of pixel (0,0) is at (0.5, 0.5)),
// depth along the optical axis, and a colour. Colours are interpolated
// linearly in screen space (Gouraud); a per-triangle label is written into a
// label buffer so the renderer knows which pixels belong to the athlete.

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace takeoff::synth {

// A projected vertex.
struct ScreenVertex {
  Eigen::Vector2f uv;      // pixels, formats.md convention
  float depth = 0;         // metres along the optical axis, > 0
  Eigen::Vector3f colour;  // linear BGR in 0..1
};

// Colour, depth and label buffers of one image.
class Raster {
 public:
  Raster(int width, int height);

  // Resets depth to +infinity, labels to 0 and colour to `background` (CV_32FC3).
  void Clear(const cv::Mat& background);
  // Draws a triangle with depth test; pixels drawn get `label`.
  void DrawTriangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c,
                    uint8_t label);
  // Sets label pixels covered by the triangle (no depth, no colour), for shadows.
  void FillLabel(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c,
                 uint8_t label, cv::Mat* labels) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const cv::Mat& colour() const { return colour_; }  // CV_32FC3
  const cv::Mat& labels() const { return labels_; }  // CV_8U
  cv::Mat& mutable_colour() { return colour_; }

 private:
  int width_;
  int height_;
  cv::Mat colour_;
  cv::Mat depth_;   // CV_32F
  cv::Mat labels_;  // CV_8U
};

}  // namespace takeoff::synth
