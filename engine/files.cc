#include "engine/files.h"
#include "text/input_file.h"

#include <unistd.h>

#include <cerrno>
#include <atomic>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace kickbench::engine {

void WriteFileAtomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const fs::path tmp = target.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) {
      throw std::invalid_argument("cannot write " + path + ": cannot create " + tmp.string() + " (" +
                                  std::strerror(errno) + ")");
    }
    out << content;
    out.close();  // the last buffered bytes are written here: a full disk shows now, not never
    if (!out) {
      const int error = errno;  // of the failed write (ENOSPC, EFBIG under a file-size limit)
      fs::remove(tmp, ec);      // no half-written temporary left behind
      throw std::invalid_argument("cannot write " + path + ": write failed (" + std::strerror(error) + ")");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp);
    throw std::invalid_argument("cannot write " + path + ": " + ec.message());
  }
}

std::string ReadFileOrThrow(const std::string& path, const std::string& what) {
  return text::ReadInputFile(path, what + " " + path, what + " " + path + ": expected a readable file, could not open it");
}

std::string ContentHash(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buffer[24];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

namespace {
std::atomic<int> g_mpi_ranks{0};
}  // namespace

void SetContextMpiRanks(int ranks) { g_mpi_ranks = ranks; }

nlohmann::json ContextBlock(int threads, uint64_t seed) {
  char host[256] = "unknown";
  ::gethostname(host, sizeof host - 1);
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  nlohmann::json context = {{"code_version", CodeVersion()},
                             {"build_type", BuildType()},
                             {"host", host},
                             {"threads", threads},
                             {"seed", seed},
                             {"date", date}};
  if (g_mpi_ranks > 0) context["mpi_ranks"] = g_mpi_ranks.load();
  return context;
}


std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::string StringPrintf(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int size = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string text(size > 0 ? size : 0, '\0');
  if (size > 0) std::vsnprintf(text.data(), text.size() + 1, format, again);
  va_end(again);
  return text;
}

}  // namespace kickbench::engine
