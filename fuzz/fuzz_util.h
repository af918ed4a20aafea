// What every fuzz target shares: the one outcome a reader may have besides success (its input
// error, std::invalid_argument), and a private file for readers that take a path.
//
// A reader that returns or throws std::invalid_argument passes; any other exception aborts
// (libFuzzer records the input as a crash), as do sanitizer reports, hangs (-timeout) and
// leaks. Not thread-safe (libFuzzer runs one input at a time).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace kickbench::fuzz {

// The input as text.
inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `read`; an input error is fine, anything else is a finding.
template <class Read>
void ExpectReadOrInputError(Read&& read) {
  try {
    read();
  } catch (const std::invalid_argument&) {
    // the reader's one input error: expected for most inputs
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: exception other than std::invalid_argument: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: non-std exception\n");
    std::abort();
  }
}

// A directory of this process's own under the system's temporary directory (made once).
inline const std::filesystem::path& PrivateDir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("kickbench_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes `text` to PrivateDir()/name and returns the path.
inline std::string WritePrivateFile(const std::string& name, const std::string& text) {
  const std::filesystem::path path = PrivateDir() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path.string();
}

}  // namespace kickbench::fuzz
