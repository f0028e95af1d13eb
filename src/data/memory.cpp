#include "seqsync/data/memory.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "seqsync/data/error.hpp"

namespace seqsync {

std::uint64_t saturated_bytes(double bytes) {
  const double top = static_cast<double>(std::numeric_limits<std::uint64_t>::max());
  if (!(bytes >= 0.0)) return 0;
  return bytes >= top ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(bytes);
}

std::uint64_t recording_bytes(double demos, double rate_hz, double seconds, double columns) {
  return saturated_bytes(demos * std::ceil(rate_hz * seconds + 1.0) * columns * kBytesPerRecordedValue);
}

bool parse_memory_size(const std::string& text, std::uint64_t& bytes) {
  if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) != 0)) return false;
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  std::string unit(end);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1.0;
  if (!unit.empty() && unit != "B") {
    const std::string prefixes = "KMGT";
    const size_t p = prefixes.find(unit[0]);
    const std::string rest = unit.substr(1);
    if (p == std::string::npos || !(rest.empty() || rest == "B" || rest == "IB")) return false;
    scale = std::pow(1024.0, static_cast<double>(p + 1));
  }
  const double value = number * scale;
  if (!std::isfinite(value) || !(value >= 1.0) || value >= 18e18) return false;
  bytes = static_cast<std::uint64_t>(value);
  return true;
}

std::string memory_text(std::uint64_t bytes) {
  const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  double v = static_cast<double>(bytes) / 1024.0;
  int u = 0;
  while (v >= 1024.0 && u < 5) v /= 1024.0, ++u;
  char buf[32];
  std::snprintf(buf, sizeof(buf), v < 10.0 ? "%.1f %s" : "%.0f %s", v, units[u]);
  return buf;
}

void check_memory(std::uint64_t estimate, std::uint64_t cap, const std::string& what, const std::string& how,
                  const std::string& advice) {
  if (estimate <= cap) return;
  throw ConfigError(what + " needs about " + memory_text(estimate) + " (" + how + "), more than the --max-memory of " +
                    memory_text(cap) + ": " + advice + ", or raise --max-memory (docs/formats.md, \"Limits\")");
}

}  // namespace seqsync
