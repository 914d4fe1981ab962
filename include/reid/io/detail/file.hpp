// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// File-system plumbing of reid::io: refusing paths the C library would silently shorten,
// reading a stream in bounded pieces, and replacing a file durably through an exclusively created
// temporary (POSIX open with O_CREAT | O_EXCL | O_NOFOLLOW), fsync, a rename and a directory fsync.
// Every failure is a reid::Error naming the file and the operating system's reason.

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#define REID_IO_POSIX 1
#else
#define REID_IO_POSIX 0
#endif

#include "reid/core/error.hpp"
#include "reid/io/detail/quote.hpp"

namespace reid::io::detail {

/// Bytes read from a stream at a time by read_bounded (into a buffer on the stack, then appended:
/// the string grows with the bytes that really arrive, never by a piece ahead of them).
inline constexpr std::size_t kReadPiece = std::size_t{1} << 14;

/// `p` as it is shown in errors: printable ASCII kept, other bytes (a NUL among them) as \xNN.
[[nodiscard]] inline std::string path_text(const std::filesystem::path& p) { return escape(p.string(), 4096); }

/// Throws reid::Error(path, 0, what) when `p` holds a NUL byte: the operating system would open
/// the path up to the NUL ("good.reidgal\0.evil" opens good.reidgal), which is never what was meant.
inline void refuse_nul(const std::filesystem::path& p) {
  const auto& n = p.native();
  const std::size_t at = n.find(std::filesystem::path::value_type{0});
  if (at != std::filesystem::path::string_type::npos)
    throw Error(path_text(p), 0,
                "the path holds a NUL byte at offset " + std::to_string(at) +
                    "; refusing it (the operating system would use the shorter path before the NUL)");
}

/// The size of `p` when it is a regular file (not a pipe, a device such as /dev/zero or a socket).
[[nodiscard]] inline std::optional<std::uintmax_t> regular_file_size(const std::filesystem::path& p) noexcept {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec) || ec) return std::nullopt;
  const std::uintmax_t n = std::filesystem::file_size(p, ec);
  if (ec) return std::nullopt;
  return n;
}

/// Appends the rest of `in` to `out` in pieces of at most kReadPiece bytes, never letting `out`
/// grow beyond `cap` bytes. Returns true at the end of the input, false when there is more than
/// `cap` (one byte more is looked at, not read). Throws reid::Error(source, 0, "out of memory
/// ...") when memory runs out, instead of letting std::bad_alloc escape.
[[nodiscard]] inline bool read_bounded(std::istream& in, std::string& out, const std::string& source, std::size_t cap) {
  std::streambuf* buf = in.rdbuf();
  if (buf == nullptr) return true;
  char piece[kReadPiece];
  try {
    for (;;) {
      if (out.size() >= cap) return std::char_traits<char>::eq_int_type(buf->sgetc(), std::char_traits<char>::eof());
      const std::size_t want = std::min(kReadPiece, cap - out.size());
      const std::streamsize n = buf->sgetn(piece, static_cast<std::streamsize>(want));
      if (n <= 0) return true;
      out.append(piece, static_cast<std::size_t>(n));
    }
  } catch (const std::bad_alloc&) {
    throw Error(source, 0,
                "out of memory after reading " + std::to_string(out.size()) + " bytes (the input is too large)");
  }
}

/// read_bounded, throwing reid::Error(source, 0, "input larger than cap bytes (limit_name; raise
/// it to read more)") when there is more.
inline void read_bounded_or_throw(std::istream& in, std::string& out, const std::string& source, std::size_t cap,
                                  const char* limit_name) {
  if (!read_bounded(in, out, source, cap))
    throw Error(source, 0,
                "input larger than " + std::to_string(cap) + " bytes (" + limit_name + "; raise it to read more)");
}

#if REID_IO_POSIX
/// The operating system's text for an errno value.
[[nodiscard]] inline std::string errno_text(int e) { return std::system_category().message(e); }

/// Test seam of replace_file (detail: not public API). When set (per thread), the step whose
/// field is non-zero fails with that errno instead of calling the system, so tests provoke the
/// failures no real file system gives on demand (a full disk, a failing fsync).
/// Thread safety: thread_local; each thread sees only its own.
struct ReplaceFileFaults {
  int write = 0;      ///< errno of the write of the temporary
  int fsync = 0;      ///< errno of fsync of the temporary
  int close = 0;      ///< errno of close of the temporary
  int rename = 0;     ///< errno of the rename over the target
  int dir_fsync = 0;  ///< errno of fsync of the directory after the rename
};
inline ReplaceFileFaults*& replace_file_faults() noexcept {
  thread_local ReplaceFileFaults* faults = nullptr;
  return faults;
}

/// Writes `bytes` to a new file in the directory of `path`, flushes it to the disk and renames it
/// over `path`, then flushes the directory, so that a failed or interrupted save never leaves a
/// truncated file under the real name. Steps:
///  1. the temporary "<name>.tmp-<pid>-<n>-<salt>" is created exclusively (O_CREAT | O_EXCL |
///     O_NOFOLLOW | O_CLOEXEC, mode 0644 before the umask): a file, directory or symbolic link
///     already there under such a name is never written through, another name is tried instead;
///  2. every byte is written, then fsync(2) (the data and the size are on the disk) and close;
///  3. rename(2) over `path` (atomic; a symbolic link at `path` is replaced, not followed);
///  4. the directory is opened and fsync'ed, so the rename itself is on the disk.
/// Power cut: before step 3 completes, `path` holds the old file (or nothing, if there was none)
/// and an orphan temporary may stay behind (never read by the loaders, safe to delete); after
/// it, `path` holds the old or the new file, whole, never a mixture: the new file's data was
/// flushed before the rename, and the rename is atomic on POSIX file systems. Once step 4 has
/// returned, it is the new file.
/// Every failure is a reid::Error naming `path`, the step and the operating system's reason
/// (errno, captured before any clean-up). In steps 1-3 the temporary is removed and `path` is
/// untouched; a failure in step 4 says that the new file is in place but its rename may not
/// survive a power cut. The new file gets mode 0644 & ~umask, not the old file's mode.
inline void replace_file(const std::filesystem::path& path, std::string_view bytes) {
  refuse_nul(path);
  const std::string where = path.string();
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  const std::string name = path.filename().string();
  if (name.empty() || name == "." || name == "..") throw Error(where, 0, "not a file name");
  const ReplaceFileFaults* faults = replace_file_faults();
  const auto injected = [&](int ReplaceFileFaults::*step) { return faults != nullptr ? faults->*step : 0; };
  static std::atomic<unsigned> counter{0};
  std::string tmp;
  int fd = -1;
  int err = 0;
  for (int attempt = 0; attempt < 64 && fd < 0; ++attempt) {
    const auto salt = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
    tmp = (dir / (name + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)) + "-" +
                  std::to_string(salt % 1000000u)))
              .string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      err = errno;
      if (err != EEXIST && err != EINTR) break;
    }
  }
  if (fd < 0)
    throw Error(where, 0, "cannot open a temporary file " + path_text(tmp) + " for writing: " + errno_text(err));
  const auto fail = [&](const std::string& what, int e) {
    ::unlink(tmp.c_str());
    throw Error(where, 0, what + " (the temporary was removed, the file is unchanged): " + errno_text(e));
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - done, std::size_t{1} << 30);
    ::ssize_t w = -1;
    int e = injected(&ReplaceFileFaults::write);
    if (e == 0) {
      w = ::write(fd, bytes.data() + done, n);
      if (w < 0) e = errno;
    }
    if (e != 0) {
      if (e == EINTR) continue;
      ::close(fd);
      fail("write to " + path_text(tmp) + " failed after " + std::to_string(done) + " of " +
               std::to_string(bytes.size()) + " bytes",
           e);
    }
    if (w == 0) {
      ::close(fd);
      fail("write to " + path_text(tmp) + " made no progress", EIO);
    }
    done += static_cast<std::size_t>(w);
  }
  // The data on the disk before the rename: otherwise a power cut after the rename can leave the
  // new name on an empty or partly written file (the metadata may reach the disk first).
  {
    int e = injected(&ReplaceFileFaults::fsync);
    if (e == 0) {
      while (::fsync(fd) != 0) {
        e = errno;
        if (e != EINTR) break;
        e = 0;
      }
    }
    if (e != 0) {
      ::close(fd);
      fail("flushing " + path_text(tmp) + " to the disk (fsync) failed", e);
    }
  }
  // Delayed write errors (NFS, quota) surface at close: a failed close is a failed save.
  {
    int e = injected(&ReplaceFileFaults::close);
    if (e != 0) {
      ::close(fd);
    } else if (::close(fd) != 0) {
      e = errno;
    }
    if (e != 0) fail("closing " + path_text(tmp) + " failed", e);
  }
  {
    int e = injected(&ReplaceFileFaults::rename);
    if (e == 0 && ::rename(tmp.c_str(), where.c_str()) != 0) e = errno;
    if (e != 0) fail("cannot replace the file with " + path_text(tmp), e);
  }
  // The rename on the disk: the directory entry lives in the directory's own blocks.
  int e = injected(&ReplaceFileFaults::dir_fsync);
  if (e == 0) {
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) {
      e = errno;
    } else {
      while (::fsync(dfd) != 0) {
        e = errno;
        if (e != EINTR) break;
        e = 0;
      }
      ::close(dfd);
    }
  }
  if (e != 0)
    throw Error(where, 0,
                "the new file is in place, but flushing its directory " + path_text(dir) +
                    " (fsync) failed: " + errno_text(e) + "; the replacement may not survive a power cut");
}
#else
/// Portable fallback of the POSIX replace_file: a uniquely named temporary written with
/// std::ofstream and renamed. Not exclusive: a link planted under the temporary name is followed;
/// not flushed to the disk (std::ofstream cannot fsync): a power cut may lose the new content.
inline void replace_file(const std::filesystem::path& path, std::string_view bytes) {
  refuse_nul(path);
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(counter.fetch_add(1)) + "-" +
         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count() % 1000000);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path.string(), 0, "cannot open " + tmp.string() + " for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw Error(path.string(), 0, "write to " + tmp.string() + " failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw Error(path.string(), 0, "cannot replace the file with " + tmp.string() + ": " + why);
  }
}
#endif

}  // namespace reid::io::detail
