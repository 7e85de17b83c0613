// The online recognizer's per-frame path allocates nothing (the project's
// rule for per-frame paths): after its first frames, Update() makes no call
// to operator new, valid and lost frames alike.
//
// This program replaces malloc with a counting one (Eigen's vectors and
// operator new both come through it), so it is a test executable of its
// own; under the sanitizers, which own malloc, it counts nothing and skips.

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "takeoff/recognize/features.h"
#include "takeoff/recognize/model.h"
#include "takeoff/recognize/recognizer.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TAKEOFF_COUNTS_MALLOC 0
#else
#define TAKEOFF_COUNTS_MALLOC 1
#endif

namespace {
std::atomic<long> allocations{0};
}  // namespace

#if TAKEOFF_COUNTS_MALLOC
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace takeoff::recognize {
namespace {

TEST(OnlineRecognizer, UpdateAllocatesNothingPerFrame) {
  if (!TAKEOFF_COUNTS_MALLOC) GTEST_SKIP() << "the sanitizers own malloc";
  {  // the counter sees Eigen's allocations
    const long before = allocations.load();
    Eigen::VectorXd v(kNumFeatures);
    v.setZero();
    ASSERT_GT(allocations.load() - before, 0);
  }
  const RecognizerModel* model = ShippedModel();
  ASSERT_NE(model, nullptr);
  ASSERT_GT(model->emission_max_z, 0.0);  // the robust scores are on this path too
  OnlineRecognizer online(*model, 60.0, 6);
  Eigen::VectorXd x = model->feature_mean;
  for (int t = 0; t < 20; ++t) online.Update(x, true);  // past the lag: decisions come out
  const long before = allocations.load();
  int decided = 0;
  for (int t = 0; t < 200; ++t) {
    x(static_cast<int>(Feature::kComHeight)) = model->feature_mean(0) + 0.01 * (t % 7);
    decided += online.Update(x, t % 50 != 49).has_value() ? 1 : 0;
  }
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_EQ(decided, 200);
}

}  // namespace
}  // namespace takeoff::recognize
