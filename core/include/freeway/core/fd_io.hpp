#pragma once
// Whole reads and writes on POSIX file descriptors (pipes, files), for the modules that
// talk to other processes or append to files.

#include <cstddef>

namespace freeway {

/// Writes all of [data, data + n) to fd, continuing after short writes and EINTR; false
/// (errno set) on any other error.
bool write_all(int fd, const void* data, std::size_t n);
/// Reads exactly n bytes from fd (continuing after EINTR); false at end of file first or
/// (errno set) on any other error.
bool read_all(int fd, void* data, std::size_t n);

}  // namespace freeway
