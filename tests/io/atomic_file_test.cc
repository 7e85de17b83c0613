#include "takeoff/io/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include "tests/testing/temp_dir.h"
#include "takeoff/core/error.h"

namespace takeoff::io {
namespace {

using testing::TempDir;

TEST(AtomicFile, WritesWholeFileAndLeavesNoTemporary) {
  TempDir dir;
  WriteFileAtomically(dir.File("a.json"), "{}\n");
  EXPECT_EQ(ReadWholeFile(dir.File("a.json"), "file"), "{}\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"a.json"});
}

TEST(AtomicFile, ReplacesExistingFile) {
  TempDir dir;
  dir.Write("a.json", "old");
  WriteFileAtomically(dir.File("a.json"), "new");
  EXPECT_EQ(ReadWholeFile(dir.File("a.json"), "file"), "new");
}

TEST(AtomicFile, LeavesNothingWhenNotCommitted) {
  TempDir dir;
  {
    AtomicFile file(dir.File("a.json"));
    file.Write("half of it");
    EXPECT_EQ(dir.Entries().size(), 1u);  // the temporary file
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(AtomicFile, FailedWriteLeavesNoFileAndKeepsOldOne) {
  TempDir dir;
  dir.Write("keep.json", "old");
  // Make writes fail (EFBIG) past 1 kB, as a full disk would.
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGXFSZ, &ignore, &previous);
  rlimit old_limit{};
  getrlimit(RLIMIT_FSIZE, &old_limit);
  rlimit small = old_limit;
  small.rlim_cur = 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string big(100000, 'x');
  EXPECT_THROW(WriteFileAtomically(dir.File("new.json"), big), Error);
  EXPECT_THROW(WriteFileAtomically(dir.File("keep.json"), big), Error);
  setrlimit(RLIMIT_FSIZE, &old_limit);
  sigaction(SIGXFSZ, &previous, nullptr);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"keep.json"});
  EXPECT_EQ(ReadWholeFile(dir.File("keep.json"), "file"), "old");
}

TEST(AtomicFile, ThrowsWhenDirectoryIsMissing) {
  TempDir dir;
  EXPECT_THROW(WriteFileAtomically(dir.File("no/such/dir/a.json"), "x"), Error);
}

TEST(ReadWholeFile, NamesFileAndProblem) {
  TempDir dir;
  try {
    ReadWholeFile(dir.File("missing.json"), "camera file");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read camera file '" + dir.File("missing.json") +
                                         "': no such file");
  }
  try {
    ReadWholeFile(dir.path(), "camera file");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read camera file '" + dir.path() + "': is a directory");
  }
}

}  // namespace
}  // namespace takeoff::io
