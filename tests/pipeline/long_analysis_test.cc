// A long video's outputs without holding them whole: analysis.json, frames.csv,
// keypoints.trc and skeleton.bvh are streamed to their temporary files
// (issue 6's memory floor), byte for byte what the in-memory texts are, and
// AnalyzePoses can take the frames instead of copying them.
//
// This program replaces the global operator new and delete with counting
// ones (live bytes and their peak), so it is a test executable of its own.

#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <new>
#include <string>

#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/pipeline/pose_analysis.h"
#include "takeoff/report/bvh_export.h"
#include "takeoff/report/frames_csv.h"
#include "takeoff/report/trc.h"
#include "tests/report/synthetic_analysis.h"
#include "tests/testing/temp_dir.h"

namespace {

std::atomic<long long> live_bytes{0};
std::atomic<long long> peak_bytes{0};

void* CountedAlloc(std::size_t size) {
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  const long long now = live_bytes += static_cast<long long>(malloc_usable_size(p));
  long long peak = peak_bytes.load(std::memory_order_relaxed);
  while (now > peak && !peak_bytes.compare_exchange_weak(peak, now)) {
  }
  return p;
}

void CountedFree(void* p) {
  if (p == nullptr) return;
  live_bytes -= static_cast<long long>(malloc_usable_size(p));
  std::free(p);
}

// Peak of the bytes C++ code holds while `fn` runs, above what it held before.
template <typename Fn>
long long PeakGrowthBytes(Fn&& fn) {
  const long long before = live_bytes.load();
  peak_bytes = before;
  fn();
  return peak_bytes.load() - before;
}

}  // namespace

void* operator new(std::size_t size) { return CountedAlloc(size); }
void* operator new[](std::size_t size) { return CountedAlloc(size); }
void operator delete(void* p) noexcept { CountedFree(p); }
void operator delete[](void* p) noexcept { CountedFree(p); }
void operator delete(void* p, std::size_t) noexcept { CountedFree(p); }
void operator delete[](void* p, std::size_t) noexcept { CountedFree(p); }

namespace takeoff {
namespace {

constexpr long long kMiB = 1 << 20;

// 6000 frames (200 s at 30 fps): analysis.json of about 14 MiB.
io::AnalysisFile LongAnalysis() {
  testing::SyntheticAnalysisSpec spec;
  spec.num_frames = 6000;
  spec.lost_frames = {100, 101, 102, 5000};
  spec.unsure_frames = {200, 201};
  return testing::SyntheticAnalysis(spec);
}

std::string FileText(const std::string& path) { return io::ReadWholeFile(path, "test output"); }

TEST(LongAnalysis, AnalysisFileIsStreamedNotHeldWhole) {
  const io::AnalysisFile analysis = LongAnalysis();
  testing::TempDir dir;
  const std::string path = dir.File("analysis.json");
  const long long growth = PeakGrowthBytes([&] { io::WriteAnalysisFile(path, analysis); });
  const auto file_bytes = static_cast<long long>(std::filesystem::file_size(path));
  ASSERT_GT(file_bytes, 8 * kMiB);  // the bound below means something
  // One 1 MiB block and one frame's pieces, not the file's text or its DOM.
  EXPECT_LT(growth, 3 * kMiB) << "file " << file_bytes << " bytes";
  EXPECT_EQ(FileText(path), io::AnalysisToJsonText(analysis));
  EXPECT_EQ(io::ReadAnalysisFile(path), analysis);
}

TEST(LongAnalysis, InvalidLateFrameLeavesNoFile) {
  io::AnalysisFile analysis = LongAnalysis();
  (*analysis.frames[5999].com)[2] = std::numeric_limits<double>::infinity();
  testing::TempDir dir;
  try {
    io::WriteAnalysisFile(dir.File("analysis.json"), analysis);
    FAIL() << "an infinite COM was written";
  } catch (const LogicError& e) {
    EXPECT_NE(std::string(e.what()).find(".frames[5999].com[2] must be a number, got null"),
              std::string::npos)
        << e.what();
  }
  // Megabytes were already written to the temporary file; none of it stays.
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(LongAnalysis, RepeatedFrameNumberIsRefused) {
  io::AnalysisFile analysis = LongAnalysis();
  analysis.frames[4000].frame = 3999;
  EXPECT_THROW(io::AnalysisToJsonText(analysis), LogicError);
}

TEST(LongAnalysis, ExportsStreamedEqualTheirTexts) {
  const io::AnalysisFile analysis = LongAnalysis();
  testing::TempDir dir;
  report::WriteFramesCsv(dir.File("frames.csv"), analysis);
  report::WriteTrc(dir.File("keypoints.trc"), analysis);
  report::WriteBvh(dir.File("skeleton.bvh"), analysis);
  const std::string csv = FileText(dir.File("frames.csv"));
  ASSERT_GT(csv.size(), static_cast<size_t>(2 * kMiB));  // several blocks
  EXPECT_EQ(csv, report::FramesCsvText(analysis));
  EXPECT_EQ(FileText(dir.File("keypoints.trc")), report::TrcText(analysis, "keypoints.trc"));
  EXPECT_EQ(FileText(dir.File("skeleton.bvh")), report::BvhText(analysis));
}

TEST(LongAnalysis, TrcIsStreamedNotHeldWhole) {
  const io::AnalysisFile analysis = LongAnalysis();
  testing::TempDir dir;
  const std::string path = dir.File("keypoints.trc");
  const long long growth = PeakGrowthBytes([&] { report::WriteTrc(path, analysis); });
  const auto file_bytes = static_cast<long long>(std::filesystem::file_size(path));
  ASSERT_GT(file_bytes, 2 * kMiB);
  // A block and the frame table (a pointer per frame), not the text.
  EXPECT_LT(growth, kMiB + kMiB / 2) << "file " << file_bytes << " bytes";
}

TEST(LongAnalysis, MovedPosesGiveTheSameAnalysisWithoutACopy) {
  testing::SyntheticAnalysisSpec spec;
  spec.num_frames = 900;
  const io::AnalysisFile poses = testing::SyntheticAnalysis(spec);
  const pipeline::PoseAnalysis copied = pipeline::AnalyzePoses(poses, {});
  io::AnalysisFile moved_poses = poses;
  const long long frames_bytes = PeakGrowthBytes([&] {
    const io::AnalysisFile copy = poses;
  });
  pipeline::PoseAnalysis moved;
  const long long growth = PeakGrowthBytes(
      [&] { moved = pipeline::AnalyzePoses(std::move(moved_poses), {}); });
  EXPECT_TRUE(moved_poses.frames.empty());
  EXPECT_EQ(moved.analysis, copied.analysis);
  EXPECT_EQ(moved.summary.num_frames, 900);
  // The copying overload holds the input and output frames at once; the
  // moving one never holds a second copy of the frames.
  const long long copied_growth =
      PeakGrowthBytes([&] { const pipeline::PoseAnalysis again = pipeline::AnalyzePoses(poses, {}); });
  EXPECT_LT(growth, copied_growth - frames_bytes / 2)
      << "frames " << frames_bytes << ", moved " << growth << ", copied " << copied_growth;
}

}  // namespace
}  // namespace takeoff
