#pragma once
// Writing output files so that nothing half-written is ever taken as done, and checking output
// paths before any work (docs/command_line.md, "What is checked before any work").
//
// A file is written to a temporary beside it ("<file>.tmp<pid>", created exclusively, so it never
// lands on another process's temporary), synced and renamed into place; every error path removes
// the temporary and throws OutputError with the operating system's reason
// ("No space left on device").
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "model/input_error.hpp"

namespace vsopt::model {

// A new temporary file beside `file`, open for writing (O_EXCL); its path in `temporary`.
// OutputError on failure.
int CreateTemporaryBeside(const std::filesystem::path& file, std::filesystem::path& temporary);

// Writes `bytes` to fd (all of them, retrying short writes) and fsyncs; false with errno set.
bool WriteAllAndSync(int fd, std::string_view bytes);

// The bytes as `file`, atomically; `kind` names the file in the message ("vehicle file").
void WriteFileAtomically(const std::filesystem::path& file, std::string_view bytes,
                         std::string_view kind);

// Why `file` cannot be written as an output (it is a directory; its folder does not exist, is
// not a folder, or cannot be written into: the OS reason of a probe file created and removed
// there; it is one of the inputs), or nullopt. Nothing is left behind.
std::optional<std::string> OutputFileProblem(const std::filesystem::path& file,
                                             std::span<const std::filesystem::path> inputs = {});

// Why `folder` cannot hold outputs: it exists and is not a folder, or it (or the nearest folder
// above it that exists, where it would be created) cannot be written into; or nullopt.
std::optional<std::string> OutputFolderProblem(const std::filesystem::path& folder);

// Whether two paths name the same file (the same inode, or the same absolute path when one does
// not exist yet).
bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace vsopt::model
