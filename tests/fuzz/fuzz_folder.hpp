// The fuzz harnesses' folders written as text (fuzz_demo_set, fuzz_import): one file after a line
// "--- NAME" each; "--- @NAME TARGET" makes NAME a symbolic link to TARGET (a name in the folder,
// /dev/zero or /dev/null) and "--- |NAME" a FIFO. Names holding '/' or NUL, naming "." or "..",
// or longer than 199 bytes are skipped (nothing may be written outside the scratch folder); any
// other name is taken as it is (hidden, backslashes, control characters, not UTF-8).
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace fuzz {

// A scratch folder of this process: <tmp>/seqsync-fuzz-<what>-<pid>.
inline const std::filesystem::path& scratch_folder(const std::string& what) {
  static const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("seqsync-fuzz-" + what + "-" + std::to_string(::getpid()));
  return dir;
}

inline bool usable_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos && name.size() < 200;
}

// Writes the folder `text` describes into `dir`; returns the names it created (files, links,
// FIFOs), in the order given.
inline std::vector<std::string> write_folder(const std::string& text, const std::filesystem::path& dir) {
  std::vector<std::string> written;
  size_t pos = text.find("--- ");
  while (pos != std::string::npos) {
    const size_t eol = text.find('\n', pos);
    const std::string header = text.substr(pos + 4, eol == std::string::npos ? std::string::npos : eol - pos - 4);
    const size_t body = eol == std::string::npos ? text.size() : eol + 1;
    const size_t next = text.find("\n--- ", body);
    const size_t end = next == std::string::npos ? text.size() : next + 1;
    pos = next == std::string::npos ? std::string::npos : next + 1;
    if (header.empty()) continue;
    if (header[0] == '@') {
      const size_t space = header.find(' ');
      if (space == std::string::npos) continue;
      const std::string name = header.substr(1, space - 1), target = header.substr(space + 1);
      if (!usable_name(name)) continue;
      if (target != "/dev/zero" && target != "/dev/null" && !usable_name(target)) continue;
      std::error_code ec;
      std::filesystem::create_symlink(target, dir / name, ec);
      if (!ec) written.push_back(name);
      continue;
    }
    if (header[0] == '|') {
      const std::string name = header.substr(1);
      if (usable_name(name) && ::mkfifo((dir / name).c_str(), 0600) == 0) written.push_back(name);
      continue;
    }
    if (!usable_name(header)) continue;
    std::ofstream out(dir / header, std::ios::binary);
    out << text.substr(body, end - body);
    written.push_back(header);
  }
  return written;
}

}  // namespace fuzz
