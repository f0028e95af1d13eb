// Writing outputs so that a failure leaves nothing half-written: write to a temporary sibling,
// then rename into place. Existing non-empty outputs are refused unless forced.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace seqsync {

// Writes `content` to `path` via a temporary sibling and rename. Refuses an existing file
// unless `force`. Throws InputError naming `path` when the path is refused (a folder, an existing
// file without `force`, a missing parent folder), MachineError naming it when writing fails.
void write_file_atomically(const std::filesystem::path& path, const std::string& content, bool force);

// Creates the folder `dir` by calling `fill(tmp)` on a fresh temporary sibling folder and renaming
// it to `dir` when `fill` returns. Refuses an existing non-empty `dir` unless `force` (an existing
// folder is then replaced). If `fill` throws, the temporary folder is removed and the error rethrown.
// Refused paths throw InputError, failing folder creation or renames MachineError (both name `dir`).
void write_folder_atomically(const std::filesystem::path& dir, bool force,
                             const std::function<void(const std::filesystem::path&)>& fill);

}  // namespace seqsync
