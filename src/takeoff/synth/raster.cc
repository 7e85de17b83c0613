#include "takeoff/synth/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace takeoff::synth {
namespace {

inline float Edge(const Eigen::Vector2f& a, const Eigen::Vector2f& b, float px, float py) {
  return (b.x() - a.x()) * (py - a.y()) - (b.y() - a.y()) * (px - a.x());
}

// Calls fn(x, y, w0, w1, w2) for every pixel whose centre is inside the triangle.
template <typename Fn>
void Scan(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c, int width,
          int height, Fn&& fn) {
  const float area = Edge(a, b, c.x(), c.y());
  if (std::abs(area) < 1e-9f) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
  const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
  const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
  const float inv_area = 1.0f / area;
  for (int y = y0; y <= y1; ++y) {
    const float py = static_cast<float>(y) + 0.5f;
    for (int x = x0; x <= x1; ++x) {
      const float px = static_cast<float>(x) + 0.5f;
      const float w0 = Edge(b, c, px, py) * inv_area;
      const float w1 = Edge(c, a, px, py) * inv_area;
      const float w2 = 1.0f - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      fn(x, y, w0, w1, w2);
    }
  }
}

}  // namespace

Raster::Raster(int width, int height)
    : width_(width),
      height_(height),
      colour_(height, width, CV_32FC3),
      depth_(height, width, CV_32F),
      labels_(height, width, CV_8U) {}

void Raster::Clear(const cv::Mat& background) {
  background.copyTo(colour_);
  depth_.setTo(std::numeric_limits<float>::infinity());
  labels_.setTo(0);
}

void Raster::DrawTriangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c,
                          uint8_t label) {
  if (a.depth <= 0 || b.depth <= 0 || c.depth <= 0) return;
  Scan(a.uv, b.uv, c.uv, width_, height_, [&](int x, int y, float w0, float w1, float w2) {
    // Perspective-correct depth: interpolate 1/z.
    const float inv_z = w0 / a.depth + w1 / b.depth + w2 / c.depth;
    const float z = 1.0f / inv_z;
    float& stored = depth_.at<float>(y, x);
    if (z >= stored) return;
    stored = z;
    const Eigen::Vector3f colour = w0 * a.colour + w1 * b.colour + w2 * c.colour;
    colour_.at<cv::Vec3f>(y, x) = cv::Vec3f(colour.x(), colour.y(), colour.z());
    labels_.at<uint8_t>(y, x) = label;
  });
}

void Raster::FillLabel(const Eigen::Vector2f& a, const Eigen::Vector2f& b,
                       const Eigen::Vector2f& c, uint8_t label, cv::Mat* labels) const {
  Scan(a, b, c, width_, height_,
       [&](int x, int y, float, float, float) { labels->at<uint8_t>(y, x) = label; });
}

}  // namespace takeoff::synth
