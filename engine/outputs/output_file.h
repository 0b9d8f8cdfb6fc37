// OutputFile: a file written once, from its start to its end, as a
// std::ostream (a run's timeseries.csv and run log: gigabytes for large
// runs). It is std::ofstream's replacement for such files, with two
// differences:
// - Written a mebibyte at a time through its own buffer (the whole piece in
//   one write(2)).
// - The page cache behind it is let go. Every kDropBytes written, the
//   kernel is asked to start writing the new bytes to the disk
//   (sync_file_range, which does not wait), and the pages of the bytes
//   written at least kDropBytes before are dropped from the cache
//   (posix_fadvise DONTNEED, which skips a page still dirty or being
//   written). So the file takes some 16-32 MiB of the page cache, not all
//   of its size, and the kernel hands the same pages over again. On this
//   project's VM a page the kernel hands out for the first time since boot
//   costs about ten times a reused one: `dd` of 1000 MiB to a new file took
//   3.8 s of system time buffered and 0.36 s with oflag=nocache (the same
//   advice), and the monitor's first 100-vehicle run on a new machine spent
//   44% of its CPU in write(2), against 12% with this (docs/benchmarks.md,
//   ninth session). Once every page has been used, the two cost the same.
// Both are hints: on a file system that ignores them (tmpfs), or for a
// file that is not a regular one (a pipe), it is a plain buffered file.
// Write errors are the stream's: a failed write(2) sets badbit, and so
// does a failed close; no data is lost by the advice (a dirty page is
// never dropped). No fsync: a run's outputs are as durable as std::ofstream's.
#pragma once

#include <cstdint>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

namespace swarm::engine {

class OutputFile : public std::ostream {
 public:
  static constexpr size_t kBufferBytes = size_t{1} << 20;
  static constexpr uint64_t kDropBytes = uint64_t{16} << 20;

  OutputFile();
  // Creates or truncates `path` (mode 0666 less the umask, as std::ofstream);
  // on failure the stream is failed (!*this) and errno says why.
  explicit OutputFile(const std::string& path);
  ~OutputFile() override;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void open(const std::string& path);  // as the constructor; sets failbit if it cannot
  bool is_open() const { return buf_.is_open(); }
  // Writes what is buffered and closes the file; sets failbit if a write or
  // the close failed (also an earlier one).
  void close();
  // Bytes handed to the kernel so far (the buffer not counted).
  uint64_t written() const { return buf_.written(); }

 private:
  class Buf : public std::streambuf {
   public:
    Buf();
    ~Buf() override;
    bool Open(const std::string& path);
    bool Close();  // false if anything failed
    bool is_open() const { return fd_ >= 0; }
    uint64_t written() const { return written_; }

   protected:
    int_type overflow(int_type c) override;
    std::streamsize xsputn(const char* s, std::streamsize n) override;
    int sync() override;

   private:
    bool Drain();  // the buffer to the file; false on a failed write(2)
    bool WriteAll(const char* p, size_t n);
    void LetGo();  // the page-cache advice, every kDropBytes
    std::vector<char> buffer_;
    int fd_ = -1;
    bool failed_ = false;
    bool advise_ = true;       // false once the file refused the advice (not a regular file)
    uint64_t written_ = 0;     // bytes handed to write(2)
    uint64_t started_ = 0;     // writeback started up to here
    uint64_t dropped_ = 0;     // dropped from the page cache up to here (as asked)
  };
  Buf buf_;
};

}  // namespace swarm::engine
