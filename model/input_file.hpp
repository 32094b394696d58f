#pragma once
// Opening the files vsopt reads (vehicle, road, road table, study, suite and result files) so that
// hostile paths are refused at once instead of hanging or reading garbage: a FIFO, a socket, a
// directory or a device is refused from its type (stat, then an open that cannot block), before
// anything is read; errors carry the operating system's reason ("Permission denied").
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "model/input_error.hpp"

namespace vsopt::model {

// The largest text input read whole (a vehicle, road, study or suite file is a few KB; a road
// table of 1 mm spacing over 10 km is about 200 MB).
inline constexpr std::size_t kMaxTextInputBytes = 512u << 20;

// Why `file` cannot be read as a regular file ("does not exist", "is a directory, not a file",
// "is a FIFO (named pipe), not a file: ...", "cannot be opened: Permission denied"), or nullopt.
// Never blocks: a FIFO is refused from its type, not opened for reading.
std::optional<std::string> InputFileProblem(const std::filesystem::path& file);

// InputFileProblem as an InputError: file, key "(file)", the reason after "the <kind> file ".
void RequireInputFile(const std::filesystem::path& file, std::string_view kind);

// The bytes of a regular file (RequireInputFile first, then read with the OS reason on failure,
// at most kMaxTextInputBytes). A UTF-8 byte-order mark at the start is dropped: editors on Windows
// write one, and it is not part of any key or header; UTF-16 text is refused as such.
std::string ReadInputText(const std::filesystem::path& file, std::string_view kind);

// "'/a/b.toml'": a path in quotes, for messages.
std::string QuotedPath(const std::filesystem::path& path);

}  // namespace vsopt::model
