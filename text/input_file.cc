#include "text/input_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace kickbench::text {

std::string ReadInputFile(const std::string& path, const std::string& label, const std::string& cannot_open) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);  // follows links
  if (!error && fs::exists(status) && !fs::is_regular_file(status)) {
    throw std::invalid_argument(label + ": expected a regular file, got " +
                                (fs::is_directory(status) ? "a directory" : "a device, socket or pipe"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(cannot_open);
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) throw std::invalid_argument(label + ": read error");
  return contents.str();
}

}  // namespace kickbench::text
