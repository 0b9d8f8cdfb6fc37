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
//   written; it gets a second try at the next call). So, on a disk that
//   keeps up, the file takes some 16-48 MiB of the page cache, not all of
//   its size, and the kernel hands the same pages over again. On this
//   project's VM a page the kernel hands out for the first time since boot
//   costs about ten times a reused one: `dd` of 1000 MiB to a new file took
//   3.8 s of system time buffered and 0.36 s with oflag=nocache (the same
//   advice), and the monitor's first 100-vehicle run on a new machine spent
//   44% of its CPU in write(2), against 12% with this (docs/benchmarks.md,
//   ninth session). Once every page has been used, the two cost the same.
// Both are hints: on a file system that ignores them (tmpfs), or for a
// file that is not a regular one (a pipe), it is a plain buffered file.
// Write errors are the stream's: a failed write(2) sets badbit, a failed
// close failbit, and so does a write-out that sync_file_range reports
// failed (EIO, ENOSPC) at the next write; error() says why. No data is lost
// by the advice (a dirty page is never dropped). No fsync: a run's outputs
// are as durable as std::ofstream's. As std::ofstream: writing while no
// file is open fails at once, open() while one is open fails and leaves it
// open (its errors are not lost), close() with none open sets failbit, and
// tellp() gives the bytes written so far (no other seek). 64-bit builds only
// (off_t of 64 bits).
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
  // on failure the stream is failed (!*this) and error() says why.
  explicit OutputFile(const std::string& path);
  ~OutputFile() override;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // As the constructor; sets failbit if it cannot, or if a file is open
  // already (which stays open, as it was).
  void open(const std::string& path);
  bool is_open() const { return buf_.is_open(); }
  // Writes what is buffered and closes the file; sets failbit if a write or
  // the close failed (also an earlier one), or if no file was open.
  void close();
  // Bytes handed to the kernel so far (the buffer not counted).
  uint64_t written() const { return buf_.written(); }
  // Why the first failure failed ("No space left on device"), or "" if
  // nothing has: for the message that names the file.
  std::string error() const;

 private:
  class Buf : public std::streambuf {
   public:
    Buf();
    ~Buf() override;
    bool Open(const std::string& path);
    bool Close();  // false if anything failed
    bool is_open() const { return fd_ >= 0; }
    uint64_t written() const { return written_; }
    int error() const { return error_; }

   protected:
    int_type overflow(int_type c) override;
    std::streamsize xsputn(const char* s, std::streamsize n) override;
    int sync() override;
    // tellp(): the position at the end (bytes written and buffered); any
    // other seek fails.
    pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override;

   private:
    bool Drain();  // the buffer to the file; false on a failed write(2)
    void Fail(int e);  // the first failure's errno is kept
    bool WriteAll(const char* p, size_t n);
    void LetGo();  // the page-cache advice, every kDropBytes
    std::vector<char> buffer_;
    int fd_ = -1;
    bool failed_ = false;
    int error_ = 0;            // errno of the first failure
    bool advise_ = true;       // false once the file refused the advice (not a regular file)
    uint64_t written_ = 0;     // bytes handed to write(2)
    uint64_t started_ = 0;     // write-out started up to here
    uint64_t begun1_ = 0;      // where the last LetGo's write-out began
    uint64_t begun2_ = 0;      // where the one before began
  };
  Buf buf_;
};

// "cannot write PATH: No space left on device" (the reason when `file` has one).
std::string CannotWrite(const std::string& path, const OutputFile& file);

}  // namespace swarm::engine
