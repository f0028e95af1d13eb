// Atomic outputs: temporary sibling + rename, so a failure never leaves a half-written result.
// A refused output path is an InputError naming it; a failing write or rename is a MachineError.
#include "seqsync/data/atomic_output.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <system_error>

#include "seqsync/data/error.hpp"

namespace seqsync {

namespace fs = std::filesystem;

namespace {

// A sibling name unique to this process and call: ".NAME.tmp-PID-N".
fs::path temporary_sibling(const fs::path& target) {
  static std::atomic<int> counter{0};
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  return parent /
         ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
}

// "out/" names the folder "out": drop a trailing separator so filename() is the folder's name.
fs::path without_trailing_separator(fs::path p) {
  while (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

bool non_empty_folder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && !fs::is_empty(p, ec);
}

}  // namespace

void write_file_atomically(const fs::path& given, const std::string& content, bool force) {
  const fs::path path = without_trailing_separator(given);
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path.string(), 0, "output is a folder, expected a file name");
  if (fs::exists(path, ec) && !force) throw InputError(path.string(), 0, "output exists; use --force to overwrite it");
  if (!path.parent_path().empty() && !fs::is_directory(path.parent_path(), ec))
    throw InputError(path.string(), 0, "output folder '" + path.parent_path().string() + "' does not exist");
  const fs::path tmp = temporary_sibling(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      throw MachineError(path.string() + ": cannot write output");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw MachineError(path.string() + ": cannot write output: " + ec.message());
  }
}

void write_folder_atomically(const fs::path& given, bool force, const std::function<void(const fs::path&)>& fill) {
  const fs::path dir = without_trailing_separator(given);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(dir.string(), 0, "output exists and is not a folder");
  if (non_empty_folder(dir) && !force)
    throw InputError(dir.string(), 0, "output folder exists and is not empty; use --force to replace it");
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  // Like mkdir -p for the parents; the output folder itself appears only complete.
  fs::create_directories(parent, ec);
  if (!fs::is_directory(parent, ec))
    throw MachineError(dir.string() + ": cannot create parent folder '" + parent.string() + "'" +
                       (ec ? ": " + ec.message() : std::string()));
  const fs::path tmp = temporary_sibling(dir);
  fs::create_directory(tmp, ec);
  if (ec) throw MachineError(dir.string() + ": cannot create output folder: " + ec.message());
  try {
    fill(tmp);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw;
  }
  // Move an existing folder aside first, so the output is always either old or new, never mixed.
  fs::path old;
  if (fs::exists(dir, ec)) {
    old = temporary_sibling(dir);
    fs::rename(dir, old, ec);
    if (ec) {
      std::error_code ignored;
      fs::remove_all(tmp, ignored);
      throw MachineError(dir.string() + ": cannot replace output folder: " + ec.message());
    }
  }
  fs::rename(tmp, dir, ec);
  if (ec) {
    std::error_code ignored;
    if (!old.empty()) fs::rename(old, dir, ignored);
    fs::remove_all(tmp, ignored);
    throw MachineError(dir.string() + ": cannot write output folder: " + ec.message());
  }
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace seqsync
