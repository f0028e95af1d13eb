// Writing outputs so that a failure or an interrupt leaves nothing half-written: write to a
// temporary sibling ".NAME.tmp-PID-N" (registered for removal on SIGINT and SIGTERM, and removed by
// a later write of the same output once process PID is gone), then rename into place. Existing
// outputs are refused unless forced; without `force`, creation is atomic (of two concurrent
// writers exactly one succeeds, the other gets "output exists"). Even with `force` only a regular
// file or a folder seqsync wrote (holding kOutputMarker) is replaced, never a device, FIFO or
// socket, nor a folder of the user's.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace seqsync {

// The file every output folder seqsync writes holds: what --force may replace.
extern const char* const kOutputMarker;  // ".seqsync-output"

// Writes `content` to `path` via a temporary sibling and rename. Refuses an existing file
// unless `force`. Throws InputError naming `path` when the path is refused (a folder, an existing
// file without `force`, a missing parent folder), MachineError naming it when writing fails.
void write_file_atomically(const std::filesystem::path& path, const std::string& content, bool force);

// Creates the folder `dir` by calling `fill(tmp)` on a fresh temporary sibling folder and renaming
// it to `dir` when `fill` returns. Refuses an existing non-empty `dir` unless `force` (an existing
// folder is then replaced). If `fill` throws, the temporary folder is removed and the error rethrown.
// Refused paths throw InputError, failing folder creation or renames MachineError (both name `dir`).
// What write_folder_atomically checks before it starts, for commands that work long before they
// write (eval): throws InputError when `dir` exists and is not a folder, is not empty (unless
// `force`), or is a non-empty folder without kOutputMarker.
void check_folder_output(const std::filesystem::path& dir, bool force);

void write_folder_atomically(const std::filesystem::path& dir, bool force,
                             const std::function<void(const std::filesystem::path&)>& fill);

// Writes `text` to `path` as it is (for the files inside a folder being filled by
// write_folder_atomically, which makes the whole folder atomic); throws MachineError naming `path`.
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace seqsync
