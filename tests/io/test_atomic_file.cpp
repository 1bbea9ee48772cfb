// Outputs are written to a temporary name and renamed, so a run killed while writing leaves the
// previous file whole. Tested with a real kill: a child process writes a large file and is killed
// mid-write.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "io/common/atomic_file.hpp"
#include "io/common/text_reader.hpp"
#include "test_util.hpp"

using namespace dkf;

TEST(AtomicFile, ReplacesContentAndLeavesNoTemporary) {
  dkf::test::TempDir d;
  io::write_file_atomic(d.path() / "a" / "x.txt", "one");
  io::write_file_atomic(d.path() / "a" / "x.txt", "two");
  EXPECT_EQ(io::read_file(d.path() / "a" / "x.txt"), "two");
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(d.path() / "a"))
    n += e.is_regular_file();
  EXPECT_EQ(n, 1);
}

TEST(AtomicFile, KilledWriterLeavesThePreviousFileIntact) {
  dkf::test::TempDir d;
  const auto target = d.path() / "solution.csv";
  io::write_file_atomic(target, "previous result\n");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // Child: write 2 GB-ish repeatedly; it is killed long before it finishes.
    const std::string big(64 << 20, 'x');
    for (int i = 0; i < 1000; ++i) io::write_file_atomic(target, big);
    _exit(0);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::string now = io::read_file(target);
  // Either the old content or one complete new version, never a torn file.
  EXPECT_TRUE(now == "previous result\n" || now.size() == (64u << 20)) << now.size();
}

TEST(AtomicFileWriter, WritesInChunksAndLeavesTheOldFileWhenNotCommitted) {
  dkf::test::TempDir d;
  const auto p = d.write("f.csv", "old\n");
  const auto entries = [&] {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(d.path())) ++n;
    return n;
  };
  {
    io::AtomicFileWriter w(p);
    for (int i = 0; i < 20000; ++i) {
      w.buffer() += "0123456789\n";
      w.maybe_flush();
    }
    // Bounded: 220 kB of rows went through a buffer of at most a chunk (plus one row).
    EXPECT_LT(w.buffer().size(), io::AtomicFileWriter::kChunkBytes);
    EXPECT_EQ(entries(), 2u);  // the old file and the temporary one
  }                            // destroyed without commit, as when an exception passes
  EXPECT_EQ(io::read_file(p), "old\n");
  EXPECT_EQ(entries(), 1u);
  io::AtomicFileWriter w(p);
  for (int i = 0; i < 20000; ++i) {
    w.buffer() += "0123456789\n";
    w.maybe_flush();
  }
  w.commit();
  EXPECT_EQ(io::read_file(p).size(), 220000u);
  EXPECT_EQ(entries(), 1u);
}
