// OutputFile (engine/outputs/output_file.h): every byte written arrives, in
// order, whatever the sizes of the writes; a failed write or open says so;
// and the page cache behind the file is let go as it is written.
#include "engine/outputs/output_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace swarm::engine {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("swarm_output_file_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(OutputFileTest, EveryByteArrivesInOrderWhateverTheSizesOfTheWrites) {
  // GIVEN writes of one character, of a few bytes, of just under, just over
  // and several times the buffer, crossing the advice's boundaries
  const std::string path = TempPath("bytes");
  std::mt19937 rng(7);
  std::string expected;
  {
    OutputFile out(path);
    ASSERT_TRUE(out);
    const size_t sizes[] = {1, 7, OutputFile::kBufferBytes - 3, OutputFile::kBufferBytes + 5,
                            3 * OutputFile::kBufferBytes, 100, 0};
    while (expected.size() < 2 * OutputFile::kDropBytes + 12345) {
      const size_t n = sizes[rng() % std::size(sizes)];
      std::string piece(n, '\0');
      for (char& c : piece) c = static_cast<char>('a' + rng() % 26);
      if (n == 1) {
        out.put(piece[0]);
      } else if (n == 100) {
        out << piece;  // formatted
      } else {
        out.write(piece.data(), static_cast<std::streamsize>(n));
      }
      expected += piece;
    }
    ASSERT_TRUE(out);
    // WHEN it is closed
    out.close();
    EXPECT_TRUE(out);
    EXPECT_EQ(out.written(), expected.size());
  }
  // THEN the file holds exactly what was written
  const std::string got = ReadAll(path);
  ASSERT_EQ(got.size(), expected.size());
  EXPECT_TRUE(got == expected);
  std::filesystem::remove(path);
}

TEST(OutputFileTest, AFileThatCannotBeOpenedFailsTheStreamAndSaysWhy) {
  OutputFile out(TempPath("no_such_dir") + "/x.csv");
  EXPECT_FALSE(out);
  EXPECT_FALSE(out.is_open());
  EXPECT_EQ(out.error(), "No such file or directory");
  EXPECT_EQ(CannotWrite("x.csv", out), "cannot write x.csv: No such file or directory");
  // Nor does a stream with no file take bytes (std::ofstream's behaviour).
  OutputFile none;
  none << "lost";
  EXPECT_FALSE(none);
}

TEST(OutputFileTest, OpenCloseAndTellpAreStdOfstreams) {
  // GIVEN a file that failed to write (/dev/full), still open
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  OutputFile out("/dev/full");
  ASSERT_TRUE(out);
  EXPECT_EQ(out.tellp(), 0);
  out << "0123456789";
  // tellp counts the buffered bytes too
  EXPECT_EQ(out.tellp(), 10);
  // WHEN another file is opened on it
  const std::string other = TempPath("second_open.csv");
  out.open(other);
  // THEN that fails and the first file stays open with its bytes: its
  // failure is not lost behind the second open
  EXPECT_FALSE(out);
  EXPECT_TRUE(out.is_open());
  EXPECT_FALSE(std::filesystem::exists(other));
  out.clear();
  out.close();
  EXPECT_FALSE(out);
  EXPECT_EQ(out.error(), "No space left on device");
  // AND a close with no file open fails, as std::ofstream's
  const std::string path = TempPath("closed_twice.csv");
  OutputFile twice(path);
  twice << "x";
  twice.close();
  EXPECT_TRUE(twice);
  twice.close();
  EXPECT_FALSE(twice);
  EXPECT_EQ(ReadAll(path), "x");
  std::filesystem::remove(path);
}

TEST(OutputFileTest, AFailedWriteFailsTheStreamAndItsClose) {
  // /dev/full refuses every write (ENOSPC): the stream must not look whole.
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  OutputFile out("/dev/full");
  ASSERT_TRUE(out);
  const std::string piece(3 * OutputFile::kBufferBytes, 'x');  // more than the buffer: written at once
  out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
  EXPECT_FALSE(out);
  OutputFile small("/dev/full");
  small << "a few bytes, still in the buffer";
  EXPECT_TRUE(small);
  small.close();  // the buffer's write fails here
  EXPECT_FALSE(small);
  EXPECT_EQ(small.error(), "No space left on device");
}

TEST(OutputFileTest, NotARegularFileIsWrittenWhole) {
  // A pipe refuses sync_file_range and posix_fadvise (ESPIPE): the bytes still go through.
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string fifo = "/proc/self/fd/" + std::to_string(fds[1]);
  std::string got;
  {
    OutputFile out(fifo);
    ASSERT_TRUE(out);
    ::close(fds[1]);
    const std::string piece(OutputFile::kDropBytes / 8, 'p');
    std::thread reader([&] {
      char b[65536];
      for (ssize_t n; (n = ::read(fds[0], b, sizeof b)) > 0;) got.append(b, static_cast<size_t>(n));
    });
    for (int k = 0; k < 20; ++k) out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
    out.close();
    EXPECT_TRUE(out);
    reader.join();
  }
  ::close(fds[0]);
  EXPECT_EQ(got.size(), 20 * (OutputFile::kDropBytes / 8));
  EXPECT_EQ(got.find_first_not_of('p'), std::string::npos);
}

// Bytes of `path` in the page cache, or -1 if they cannot be counted.
long ResidentBytes(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  const auto size = static_cast<size_t>(std::filesystem::file_size(path));
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) return -1;
  const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> in((size + page - 1) / page);
  long resident = -1;
  if (::mincore(map, size, in.data()) == 0) {
    resident = 0;
    for (unsigned char c : in) resident += (c & 1) ? static_cast<long>(page) : 0;
  }
  ::munmap(map, size);
  return resident;
}

// True if this file system drops a clean file's pages when asked (not
// tmpfs, nor an overlay on one): a small file written, synced, let go.
bool DropsCleanPages(const std::string& path) {
  {
    std::ofstream(path, std::ios::binary) << std::string(1 << 20, 'd');
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool asked = ::fdatasync(fd) == 0 && ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED) == 0;
  ::close(fd);
  const long resident = ResidentBytes(path);
  std::filesystem::remove(path);
  return asked && resident >= 0 && resident < (1 << 19);
}

TEST(OutputFileTest, ThePageCacheBehindTheFileIsLetGo) {
  const std::string path = TempPath("cache");
  if (!DropsCleanPages(TempPath("probe"))) {
    GTEST_SKIP() << "the temporary folder's file system keeps its pages (a tmpfs?)";
  }
  // GIVEN 8 pieces of kDropBytes, each flushed and then made clean on the
  // disk by another descriptor's fdatasync (so the test does not depend on
  // how fast the disk writes back; a dirty page is never dropped)
  const std::string piece(OutputFile::kDropBytes, 'c');
  OutputFile out(path);
  ASSERT_TRUE(out);
  const int sync_fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(sync_fd, 0);
  for (int k = 0; k < 8; ++k) {
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
    out.flush();
    ASSERT_EQ(::fdatasync(sync_fd), 0);
  }
  ::close(sync_fd);
  out.close();
  ASSERT_TRUE(out);
  // THEN at most the last three pieces are in the page cache, not all 8
  // (a std::ofstream keeps all of them; kernel read-ahead cannot add pages
  // here: nothing read the file)
  const long resident = ResidentBytes(path);
  ASSERT_GE(resident, 0) << "mincore";
  EXPECT_LE(resident, static_cast<long>(3 * OutputFile::kDropBytes)) << resident / (1 << 20) << " MiB of 128 resident";
  EXPECT_EQ(std::filesystem::file_size(path), 8 * OutputFile::kDropBytes);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace swarm::engine
