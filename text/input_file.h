// Reading an input file whole, as every reader does (suites, robot files, kicks, CSVs, plans):
// only a regular file (or a link to one) is read. A directory would read as empty text and a
// device or pipe (/dev/zero, /dev/stdin) might never end, so both are refused with one line.
#pragma once

#include <string>

namespace kickbench::text {

// The bytes of `path`. std::invalid_argument: `cannot_open` when it cannot be opened (absent,
// no permission), "<label>: expected a regular file, got a directory" (or "a device, socket or
// pipe") when it is not a regular file, "<label>: read error" when reading fails.
std::string ReadInputFile(const std::string& path, const std::string& label, const std::string& cannot_open);

}  // namespace kickbench::text
