#include "takeoff/vision/export.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "takeoff/core/error.h"
#include "takeoff/core/progress.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/io/video_sink.h"
#include "takeoff/io/video_source.h"

namespace takeoff::vision {
namespace {

std::string SizeText(const cv::Size& size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}


}  // namespace

BackgroundModel LoadBackgroundImage(const std::string& path, const cv::Size& video_size) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError("cannot read background image '" + path + "': no such file");
  }
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) {
    throw InputError("cannot read background image '" + path + "': not an image OpenCV decodes");
  }
  if (image.size() != video_size) {
    throw InputError("background image '" + path + "' is " + SizeText(image.size()) +
                     " but the video is " + SizeText(video_size));
  }
  return BackgroundModel::FromImage(image);
}

void ExportOptions::Check() const {
  background.Check();
  evidence.Check();
}

ExportSummary ExportEvidence(const std::string& video, const std::string& out_dir,
                             const ExportOptions& options) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  ExportSummary summary;
  std::unique_ptr<io::VideoSource> source = io::OpenVideo(video);
  const io::VideoProperties properties = source->properties();
  const cv::Size size(properties.width, properties.height);
  cv::Mat frame;

  BackgroundModel background;
  if (!options.background_path.empty()) {
    background = LoadBackgroundImage(options.background_path, size);
  } else {
    BackgroundLearner learner(options.background);
    ProgressBar bar("background", properties.frame_count, options.progress);
    while (source->Read(&frame, nullptr)) {
      learner.Add(frame);
      bar.Update(source->frames_read());
    }
    bar.Finish();
    background = learner.Learn(&summary.background);
    source = io::OpenVideo(video);
  }

  std::error_code error;
  std::filesystem::create_directories(out_dir + "/masks", error);
  if (error) {
    throw Error(ExitCode::kFailure,
                "cannot create folder '" + out_dir + "/masks': " + error.message());
  }
  std::unique_ptr<io::VideoSink> preview;
  if (options.write_preview) {
    preview = std::make_unique<io::VideoSink>(out_dir + "/preview.mp4", 2 * size.width,
                                              size.height, properties.fps);
  }
  EvidenceExtractor extractor(background, options.evidence);
  Evidence evidence;
  cv::Mat side_by_side(size.height, 2 * size.width, CV_8UC3);
  std::vector<uchar> png;
  std::string csv =
      "frame,no_person,several_people,moving_camera,lighting_change,cut_by_border,people,"
      "foreground_fraction,camera_shift_px,brightness_ratio\n";
  ProgressBar bar("evidence", properties.frame_count, options.progress);
  char name[32];
  char line[160];
  while (source->Read(&frame, nullptr)) {
    extractor.Compute(frame, &evidence);
    const FrameStatus& s = evidence.status;
    summary.no_person_frames += s.no_person ? 1 : 0;
    summary.several_people_frames += s.several_people ? 1 : 0;
    summary.moving_camera_frames += s.moving_camera ? 1 : 0;
    summary.lighting_change_frames += s.lighting_change ? 1 : 0;
    summary.cut_by_border_frames += s.cut_by_border ? 1 : 0;
    std::snprintf(line, sizeof(line), "%d,%d,%d,%d,%d,%d,%d,%.5f,%.3f,%.4f\n", summary.frames,
                  s.no_person, s.several_people, s.moving_camera, s.lighting_change,
                  s.cut_by_border, s.people, s.foreground_fraction, s.camera_shift_px,
                  s.brightness_ratio);
    csv += line;

    std::snprintf(name, sizeof(name), "/masks/%04d.png", summary.frames);
    cv::imencode(".png", evidence.silhouette, png);
    io::WriteFileAtomically(out_dir + name,
                            std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    if (preview) {
      frame.copyTo(side_by_side(cv::Rect(0, 0, size.width, size.height)));
      cv::Mat right = side_by_side(cv::Rect(size.width, 0, size.width, size.height));
      cv::cvtColor(evidence.silhouette, right, cv::COLOR_GRAY2BGR);
      preview->Write(side_by_side);
    }
    ++summary.frames;
    bar.Update(summary.frames);
  }
  bar.Finish();
  if (source->status() == io::StreamStatus::kFailed) {
    throw InputError("video '" + video + "' " + source->StatusMessage());
  }
  if (preview) preview->Close();
  io::WriteFileAtomically(out_dir + "/status.csv", csv);
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char message[256];
  std::snprintf(message, sizeof(message),
                "%d frames to %s: no person in %d, several people in %d, moving camera in %d, "
                "lighting change in %d, athlete cut by the border in %d",
                summary.frames, out_dir.c_str(), summary.no_person_frames,
                summary.several_people_frames, summary.moving_camera_frames,
                summary.lighting_change_frames, summary.cut_by_border_frames);
  summary.message = message;
  return summary;
}

}  // namespace takeoff::vision
