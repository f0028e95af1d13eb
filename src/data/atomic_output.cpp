// Atomic outputs: temporary sibling + rename, so a failure never leaves a half-written result.
// A refused output path is an InputError naming it; a failing write or rename is a MachineError.
// Without --force an output is created with renameat2(RENAME_NOREPLACE) (or link() for a file), so
// of two concurrent writers exactly one wins; with --force only a regular file or a folder seqsync
// wrote (it holds kOutputMarker) is replaced, a folder by an atomic exchange.
#include "seqsync/data/atomic_output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/version.hpp"

namespace seqsync {

namespace fs = std::filesystem;

namespace {

const std::string kTemporaryTag = ".tmp-";

// A sibling name unique to this process and call: ".NAME.tmp-PID-N".
fs::path temporary_sibling(const fs::path& target) {
  static std::atomic<int> counter{0};
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  return parent / ("." + target.filename().string() + kTemporaryTag + std::to_string(::getpid()) + "-" +
                   std::to_string(counter++));
}

// Removes ".NAME.tmp-PID-N" siblings of `target` left by processes that no longer exist (killed
// with SIGKILL, or a machine that went down). A live PID, ours included, is left alone.
void remove_stale_siblings(const fs::path& target) {
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = "." + target.filename().string() + kTemporaryTag;
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos || rest.find_first_not_of("0123456789-") != std::string::npos) continue;
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    fs::remove_all(it->path(), ignored);
  }
}

// "out/" names the folder "out": drop a trailing separator so filename() is the folder's name.
fs::path without_trailing_separator(fs::path p) {
  while (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

// What `st` is, for a message: "a character device", ...
const char* kind_of(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "a folder";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a regular file";
}

// Renames `from` to `to` only if `to` does not exist: false when it does. Filesystems without
// renameat2 fall back to a check and a rename (not atomic there).
bool rename_no_replace(const fs::path& from, const fs::path& to, std::error_code& ec) {
  ec.clear();
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return true;
  if (errno == EEXIST || errno == ENOTEMPTY) return false;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) {
    ec.assign(errno, std::generic_category());
    return true;
  }
  std::error_code probe;
  if (fs::exists(fs::symlink_status(to, probe))) return false;
  fs::rename(from, to, ec);
  return true;
}

// A temporary that is removed on an interrupt until it is renamed into place.
struct Temporary {
  fs::path path;
  explicit Temporary(fs::path p) : path(std::move(p)) { register_temporary(path); }
  ~Temporary() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
    unregister_temporary(path);
  }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;
};

}  // namespace

const char* const kOutputMarker = ".seqsync-output";

void write_file_atomically(const fs::path& given, const std::string& content, bool force) {
  const fs::path path = without_trailing_separator(given);
  std::error_code ec;
  struct stat st {};
  const bool exists = ::lstat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw InputError(path.string(), 0, "output is a folder, expected a file name");
  // A link is replaced itself, never what it points to; anything else but a regular file is refused.
  if (exists && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
    throw InputError(path.string(), 0,
                     std::string("output exists and is ") + kind_of(st) +
                         ": seqsync replaces only regular files, even with --force");
  if (exists && !force) throw InputError(path.string(), 0, "output exists; use --force to overwrite it");
  if (!path.parent_path().empty() && !fs::is_directory(path.parent_path(), ec))
    throw InputError(path.string(), 0, "output folder '" + path.parent_path().string() + "' does not exist");
  remove_stale_siblings(path);
  const Temporary tmp(temporary_sibling(path));
  {
    std::ofstream out(tmp.path, std::ios::binary);
    out << content;
    out.close();
    if (!out) throw MachineError(path.string() + ": cannot write output");
  }
  if (force) {
    fs::rename(tmp.path, path, ec);
  } else if (::link(tmp.path.c_str(), path.c_str()) != 0) {
    // link() refuses an existing target atomically; where links are unsupported, renameat2.
    if (errno == EEXIST) throw InputError(path.string(), 0, "output exists; use --force to overwrite it");
    if (!rename_no_replace(tmp.path, path, ec))
      throw InputError(path.string(), 0, "output exists; use --force to overwrite it");
  }
  if (ec) throw MachineError(path.string() + ": cannot write output: " + ec.message());
}

void check_folder_output(const fs::path& given, bool force) {
  const fs::path dir = without_trailing_separator(given);
  std::error_code ec;
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) return;
  if (!S_ISDIR(st.st_mode)) throw InputError(dir.string(), 0, "output exists and is not a folder");
  if (fs::is_empty(dir, ec)) return;
  if (!force) throw InputError(dir.string(), 0, "output folder exists and is not empty; use --force to replace it");
  // --force replaces seqsync's own outputs only: never a folder of the user's.
  if (!fs::exists(dir / kOutputMarker, ec))
    throw InputError(dir.string(), 0,
                     std::string("output folder exists and was not written by seqsync (it has no ") + kOutputMarker +
                         "): --force replaces only seqsync's outputs; remove it yourself or choose another folder");
}

void write_folder_atomically(const fs::path& given, bool force, const std::function<void(const fs::path&)>& fill) {
  const fs::path dir = without_trailing_separator(given);
  std::error_code ec;
  const auto refuse_existing = [&]() {
    throw InputError(dir.string(), 0, "output folder exists and is not empty; use --force to replace it");
  };
  check_folder_output(dir, force);
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  // Like mkdir -p for the parents; the output folder itself appears only complete.
  fs::create_directories(parent, ec);
  if (!fs::is_directory(parent, ec))
    throw MachineError(dir.string() + ": cannot create parent folder '" + parent.string() + "'" +
                       (ec ? ": " + ec.message() : std::string()));
  remove_stale_siblings(dir);
  const Temporary tmp(temporary_sibling(dir));
  fs::create_directory(tmp.path, ec);
  if (ec) throw MachineError(dir.string() + ": cannot create output folder: " + ec.message());
  fill(tmp.path);  // on an exception, ~Temporary removes the folder
  {
    std::ofstream marker(tmp.path / kOutputMarker, std::ios::binary);
    marker << "written by seqsync " << kVersion << "\n";
    if (!marker) throw MachineError(dir.string() + ": cannot write output folder");
  }
  check_folder_output(dir, force);  // again: the folder may have appeared while `fill` ran
  // An existing empty folder is replaced like a missing one; of two writers exactly one wins.
  if (!force && fs::is_directory(dir, ec)) ::rmdir(dir.c_str());
  if (!force || !fs::exists(fs::symlink_status(dir, ec))) {
    if (!rename_no_replace(tmp.path, dir, ec)) refuse_existing();
    if (ec) throw MachineError(dir.string() + ": cannot write output folder: " + ec.message());
    return;
  }
  // --force over an existing folder: exchange the two at once (the output is always old or new,
  // never missing), then the temporary holds the old one and is removed.
  if (::renameat2(AT_FDCWD, tmp.path.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) == 0) return;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw MachineError(dir.string() + ": cannot replace output folder: " + std::strerror(errno));
  // No exchange on this filesystem: move the old folder aside, then the new one in.
  const Temporary old(temporary_sibling(dir));
  fs::rename(dir, old.path, ec);
  if (ec) throw MachineError(dir.string() + ": cannot replace output folder: " + ec.message());
  fs::rename(tmp.path, dir, ec);
  if (ec) {
    std::error_code ignored;
    fs::rename(old.path, dir, ignored);
    throw MachineError(dir.string() + ": cannot write output folder: " + ec.message());
  }
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw MachineError(path.string() + ": cannot write");
}

}  // namespace seqsync
