// Result files: written atomically, read with a one-line error, identified by a content
// hash, and the context block every result file starts with.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace kickbench::engine {

// Writes `content` to `path` through a temporary file in the same directory and a rename, so
// a reader never sees a half-written file. Creates missing parent directories. Throws
// std::invalid_argument naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& content);

// The bytes of the file at `path`; throws std::invalid_argument "<what> <path>: expected a
// readable file, could not open it" otherwise.
std::string ReadFileOrThrow(const std::string& path, const std::string& what);

// 16 hex digits of the 64-bit FNV-1a hash of `bytes`: identifies an input (a suite, a step
// response file, the binary) in result files.
std::string ContentHash(std::string_view bytes);

// The code version (git describe at configure time) and the build type (CMake's).
std::string CodeVersion();
std::string BuildType();

// Context block: code version, build type, host, threads, seed, date (UTC, ISO 8601).
nlohmann::json ContextBlock(int threads, uint64_t seed);
// Under MPI (engine/mpi/mpi_executor.h sets it on rank 0): the job's rank count, which the
// context block then records as `mpi_ranks` (its `threads` are per rank). 0: no MPI job.
void SetContextMpiRanks(int ranks);

// `value` printed with the printf `format` ("%.3g"), as a string.
std::string Format(const char* format, double value);

// printf's `format` applied to `args`, as a string of any length: the commands' tables are
// printf formats, and a library builds them for the command to print.
std::string StringPrintf(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace kickbench::engine
