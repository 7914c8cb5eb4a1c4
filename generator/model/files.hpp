// Writing a folder of results all or nothing: every file goes to a temporary name created
// with O_EXCL | O_NOFOLLOW (a planted file or symlink there is never followed or
// overwritten) and is renamed into place only when all of them were written.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace dhgen {

/// Files to write: path and contents.
using FileSet = std::vector<std::pair<std::filesystem::path, std::string>>;

/// Writes every file of `files` (creating their folders), or none of them: on any failure the
/// temporaries are removed, targets already there are left as they were, and
/// std::runtime_error names the file and the reason. A target that exists and is not a
/// regular file (a folder, a symlink) is an error.
void write_files(const FileSet& files);

/// Whether `name` begins with `prefix` and then the id of a process ("<prefix><pid>-...") that
/// is no longer running: a temporary that process created and was killed before removing.
/// (A process of another PID namespace sharing the folder looks gone too: see docs/security.md.)
bool left_by_dead_process(const std::string& name, const std::string& prefix);

/// Removes what write_files left in `folder` when it was killed (kill -9) mid-write: regular
/// files of this user named `<file>.tmp-<pid>-<number>` whose process is gone. write_files
/// calls it for each folder it writes in.
void remove_abandoned_temporaries(const std::filesystem::path& folder);

/// One file, the same way.
void write_file(const std::filesystem::path& path, const std::string& contents);

/// Creates the file `name` (mode 0600) in the open folder `folder` and writes `contents`; a
/// file, folder or symlink already there is an error (std::runtime_error naming `name`).
void create_file_at(int folder, const std::string& name, const std::string& contents);

}  // namespace dhgen
