// The checks every input file passes before it is read (read_file's, demo_set.hpp), for readers
// that open a file through another library (HDF5) rather than read it whole.
#pragma once

#include <cstdint>
#include <filesystem>

namespace seqsync {

// Throws InputError(path, 0, ...) unless `path` (followed through links) is a regular file of at
// most `max_bytes`: a folder, a device, a FIFO or a socket is refused without blocking. Returns its
// size in bytes.
std::uintmax_t require_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes);

}  // namespace seqsync
