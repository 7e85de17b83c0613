#pragma once

// Synthetic scenes for the vision tests: a textured static background, sensor
// noise, and flat-coloured "people" drawn on it.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace takeoff::vision::testing {

// A smooth random texture (wall above, floor below), CV_8UC3.
inline cv::Mat MakeBackground(cv::Size size, uint64_t seed = 1) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32FC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 3.0);
  cv::Mat scene(size, CV_32FC3);
  const int horizon = size.height * 3 / 5;
  scene(cv::Rect(0, 0, size.width, horizon)).setTo(cv::Scalar(150, 140, 130));
  scene(cv::Rect(0, horizon, size.width, size.height - horizon)).setTo(cv::Scalar(60, 110, 170));
  cv::Mat out;
  cv::addWeighted(scene, 1.0, noise, 0.5, -64.0, out);
  // Planks: a few darker stripes on the floor.
  for (int x = 0; x < size.width; x += 23) {
    cv::line(out, {x, horizon}, {x - 30, size.height}, cv::Scalar(45, 90, 140), 2);
  }
  cv::Mat bgr;
  out.convertTo(bgr, CV_8UC3);
  return bgr;
}

// `clean` plus Gaussian sensor noise of `sigma` levels.
inline cv::Mat AddNoise(const cv::Mat& clean, cv::RNG& rng, double sigma = 2.0) {
  cv::Mat noise(clean.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma));
  cv::Mat out;
  cv::add(clean, noise, out, cv::noArray(), CV_8UC3);
  return out;
}

// Draws a person-like shape (head and body) in `box` on `image`; returns its mask.
inline cv::Mat DrawPerson(cv::Mat* image, const cv::Rect& box,
                          cv::Scalar colour = cv::Scalar(40, 30, 200)) {
  cv::Mat mask(image->size(), CV_8UC1, cv::Scalar(0));
  const int head = box.width / 2;
  cv::circle(mask, {box.x + box.width / 2, box.y + head / 2}, head / 2, cv::Scalar(255), -1);
  cv::rectangle(mask, cv::Rect(box.x, box.y + head, box.width, box.height - head), cv::Scalar(255),
                -1);
  image->setTo(colour, mask);
  return mask;
}

// Intersection over union of two masks.
inline double Iou(const cv::Mat& a, const cv::Mat& b) {
  const int uni = cv::countNonZero(a | b);
  return uni == 0 ? 1.0 : static_cast<double>(cv::countNonZero(a & b)) / uni;
}

}  // namespace takeoff::vision::testing
