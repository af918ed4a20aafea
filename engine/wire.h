// Trial outcomes as bytes, for a process that did not run the trial (the MPI executor,
// engine/mpi/mpi_executor.h): every field of harness::TrialOutcome, doubles as their raw IEEE
// 754 bits (NaN payloads, -0.0 and infinities included), so a decoded outcome is the encoded
// one bit for bit and the files written from it are byte-identical to a single process's.
//
// Format: little-endian fixed-width integers; a string is its length (u32) and its bytes; a
// double is the u64 of its bits. The format is this build's own (both ends run the same
// binary; the MPI executor checks that they do), not a file format.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "harness/trial.h"

namespace kickbench::engine {

// Appends values to a byte string.
class WireWriter {
 public:
  void U8(uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void U32(uint32_t v) { Fixed(v, 4); }
  void I32(int32_t v) { Fixed(static_cast<uint32_t>(v), 4); }
  void U64(uint64_t v) { Fixed(v, 8); }
  void Double(double v);
  void String(std::string_view s);
  const std::string& bytes() const { return bytes_; }

 private:
  void Fixed(uint64_t v, int n);
  std::string bytes_;
};

// Reads values back in the order they were written; throws std::runtime_error (naming
// `what`) when the bytes end early or a value is out of range.
class WireReader {
 public:
  WireReader(std::string_view bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  uint8_t U8() { return static_cast<uint8_t>(Fixed(1)); }
  uint32_t U32() { return static_cast<uint32_t>(Fixed(4)); }
  int32_t I32() { return static_cast<int32_t>(static_cast<uint32_t>(Fixed(4))); }
  uint64_t U64() { return Fixed(8); }
  double Double();
  std::string String();
  bool AtEnd() const { return position_ == bytes_.size(); }

 private:
  uint64_t Fixed(int n);
  std::string_view bytes_;
  std::string what_;
  size_t position_ = 0;
};

// Every field of `outcome`; DecodeOutcome reads one back (std::runtime_error for bytes that
// are not an encoded outcome).
void EncodeOutcome(const harness::TrialOutcome& outcome, WireWriter* out);
harness::TrialOutcome DecodeOutcome(WireReader* in);

}  // namespace kickbench::engine
