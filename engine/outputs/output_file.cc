#include "engine/outputs/output_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace swarm::engine {

// No put area while no file is open: a write then fails at once (overflow).
OutputFile::Buf::Buf() : buffer_(kBufferBytes) { setp(nullptr, nullptr); }

OutputFile::Buf::~Buf() { Close(); }

bool OutputFile::Buf::Open(const std::string& path) {
  if (fd_ >= 0) return false;  // one open already: it stays as it is (std::filebuf::open)
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  failed_ = false;
  error_ = 0;
  if (fd_ < 0) Fail(errno);
  advise_ = true;
  written_ = started_ = begun1_ = begun2_ = 0;
  if (fd_ >= 0) setp(buffer_.data(), buffer_.data() + buffer_.size());
  return fd_ >= 0;
}

bool OutputFile::Buf::Close() {
  if (fd_ < 0) return !failed_;
  Drain();  // a failed write is kept in failed_
  if (::close(fd_) != 0) Fail(errno);
  fd_ = -1;
  setp(nullptr, nullptr);
  return !failed_;
}

bool OutputFile::Buf::WriteAll(const char* p, size_t n) {
  if (fd_ < 0 || failed_) return false;
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      Fail(errno);
      return false;
    }
    if (w == 0) {  // no progress (not seen on a file): not whole
      Fail(EIO);
      return false;
    }
    p += w;
    n -= static_cast<size_t>(w);
    written_ += static_cast<uint64_t>(w);
  }
  LetGo();
  return true;
}

void OutputFile::Buf::Fail(int e) {
  if (!failed_) error_ = e;
  failed_ = true;
}

bool OutputFile::Buf::Drain() {
  if (fd_ < 0) return false;
  const size_t n = static_cast<size_t>(pptr() - pbase());
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  return n == 0 ? !failed_ : WriteAll(buffer_.data(), n);
}

void OutputFile::Buf::LetGo() {
  if (!advise_ || written_ - started_ < kDropBytes) return;
  // The new bytes to the disk, without waiting for it.
#ifdef __linux__
  if (::sync_file_range(fd_, static_cast<off_t>(started_), static_cast<off_t>(written_ - started_),
                        SYNC_FILE_RANGE_WRITE) != 0) {
    if (errno == EIO || errno == ENOSPC) {
      Fail(errno);  // the write-out failed: the file is not whole
      return;
    }
    if (errno == ESPIPE || errno == EINVAL) advise_ = false;  // not a regular file, or no such advice here
  }
#endif
  // The bytes whose write-out began at the last call leave the page cache,
  // and those of the call before once more (a page still being written is
  // skipped, and gets this second try): [begun2_, begun).
  const uint64_t begun = started_;
  started_ = written_;
  if (advise_ && begun > begun2_) {
    const int e = ::posix_fadvise(fd_, static_cast<off_t>(begun2_), static_cast<off_t>(begun - begun2_),
                                  POSIX_FADV_DONTNEED);
    if (e == ESPIPE || e == EINVAL) advise_ = false;
  }
  begun2_ = begun1_;
  begun1_ = begun;
}

OutputFile::Buf::int_type OutputFile::Buf::overflow(int_type c) {
  if (!Drain()) return traits_type::eof();  // also when no file is open
  if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
  *pptr() = traits_type::to_char_type(c);
  pbump(1);
  return c;
}

std::streamsize OutputFile::Buf::xsputn(const char* s, std::streamsize n) {
  if (n <= 0 || fd_ < 0) return 0;
  const auto size = static_cast<size_t>(n);
  if (size <= static_cast<size_t>(epptr() - pptr())) {
    std::memcpy(pptr(), s, size);
    pbump(static_cast<int>(size));
    return n;
  }
  if (!Drain()) return 0;
  if (size >= buffer_.size()) return WriteAll(s, size) ? n : 0;  // more than the buffer holds: as it is
  std::memcpy(pptr(), s, size);
  pbump(static_cast<int>(size));
  return n;
}

int OutputFile::Buf::sync() { return Drain() ? 0 : -1; }

OutputFile::Buf::pos_type OutputFile::Buf::seekoff(off_type off, std::ios_base::seekdir dir,
                                                   std::ios_base::openmode which) {
  if (fd_ < 0 || off != 0 || dir != std::ios_base::cur || (which & std::ios_base::out) == 0) {
    return pos_type(off_type(-1));
  }
  return pos_type(static_cast<off_type>(written_ + static_cast<uint64_t>(pptr() - pbase())));
}

OutputFile::OutputFile() : std::ostream(nullptr) { rdbuf(&buf_); }

OutputFile::OutputFile(const std::string& path) : OutputFile() { open(path); }

OutputFile::~OutputFile() { buf_.Close(); }

void OutputFile::open(const std::string& path) {
  if (buf_.Open(path)) {
    clear();
  } else {
    setstate(std::ios::failbit);
  }
}

std::string OutputFile::error() const { return buf_.error() == 0 ? "" : std::strerror(buf_.error()); }

std::string CannotWrite(const std::string& path, const OutputFile& file) {
  const std::string why = file.error();
  return "cannot write " + path + (why.empty() ? "" : ": " + why);
}

void OutputFile::close() {
  // With no file open, a failure, as std::ofstream::close.
  if (!buf_.is_open() || !buf_.Close()) setstate(std::ios::failbit);
}

}  // namespace swarm::engine
