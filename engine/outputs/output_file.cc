#include "engine/outputs/output_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace swarm::engine {

OutputFile::Buf::Buf() : buffer_(kBufferBytes) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }

OutputFile::Buf::~Buf() { Close(); }

bool OutputFile::Buf::Open(const std::string& path) {
  Close();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  failed_ = fd_ < 0;
  advise_ = true;
  written_ = started_ = dropped_ = 0;
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  return fd_ >= 0;
}

bool OutputFile::Buf::Close() {
  if (fd_ < 0) return !failed_;
  bool ok = Drain();
  if (::close(fd_) != 0) ok = false;
  fd_ = -1;
  return ok && !failed_;
}

bool OutputFile::Buf::WriteAll(const char* p, size_t n) {
  if (fd_ < 0 || failed_) return false;
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
      return false;
    }
    p += w;
    n -= static_cast<size_t>(w);
    written_ += static_cast<uint64_t>(w);
  }
  LetGo();
  return true;
}

bool OutputFile::Buf::Drain() {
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
    if (errno == EIO) {
      failed_ = true;  // the disk refused them: the file is not whole
      return;
    }
    if (errno == ESPIPE || errno == EINVAL) advise_ = false;  // not a regular file, or no such advice here
  }
#endif
  const uint64_t begun = started_;
  started_ = written_;
  // The bytes whose write-out began at least kDropBytes ago leave the page
  // cache; the range before them once more (a page then still being
  // written is skipped, and gets this second try).
  const uint64_t from = dropped_ >= kDropBytes ? dropped_ - kDropBytes : 0;
  if (advise_ && begun > from) {
    const int e = ::posix_fadvise(fd_, static_cast<off_t>(from), static_cast<off_t>(begun - from), POSIX_FADV_DONTNEED);
    if (e == ESPIPE || e == EINVAL) advise_ = false;
  }
  dropped_ = begun;
}

OutputFile::Buf::int_type OutputFile::Buf::overflow(int_type c) {
  if (!Drain()) return traits_type::eof();
  if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
  *pptr() = traits_type::to_char_type(c);
  pbump(1);
  return c;
}

std::streamsize OutputFile::Buf::xsputn(const char* s, std::streamsize n) {
  if (n <= 0) return 0;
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

void OutputFile::close() {
  if (!buf_.Close()) setstate(std::ios::failbit);
}

}  // namespace swarm::engine
