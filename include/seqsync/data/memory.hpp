// Memory a command will need, estimated from its options before it starts, against a cap
// (docs/formats.md, "Limits"): a run that cannot fit is refused at once with what to change, instead
// of ending in std::bad_alloc after minutes.
#pragma once

#include <cstdint>
#include <string>

namespace seqsync {

// The default cap of a command's estimated memory (--max-memory raises it): 4 GiB.
inline constexpr std::uint64_t kDefaultMaxMemoryBytes = std::uint64_t{4} << 30;

// Bytes held per recorded value: the parsed double and its text in a CSV being written.
inline constexpr double kBytesPerRecordedValue = 32.0;

// `bytes` as a byte count, saturated at the largest instead of wrapping (0 for NaN or negative).
std::uint64_t saturated_bytes(double bytes);

// The estimated bytes of `demos` recordings of at most `seconds` each, sampled at `rate_hz`, with
// `columns` values per sample (t, the features and a label per flow). Saturates instead of wrapping.
std::uint64_t recording_bytes(double demos, double rate_hz, double seconds, double columns);

// "4G", "512M", "64k", "1.5GiB" or a plain number of bytes (k, M, G, T: powers of 1024, with or
// without "iB" or "B"). False on anything else, zero included.
bool parse_memory_size(const std::string& text, std::uint64_t& bytes);
// Bytes as "3.2 GiB", "12 MiB", "900 bytes".
std::string memory_text(std::uint64_t bytes);

// Throws ConfigError when `estimate` exceeds `cap`: "<what> needs about 38 GiB (<how>), more than
// the --max-memory of 4 GiB: <advice>, or raise --max-memory".
void check_memory(std::uint64_t estimate, std::uint64_t cap, const std::string& what, const std::string& how,
                  const std::string& advice);

}  // namespace seqsync
