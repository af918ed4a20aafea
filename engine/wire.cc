#include "engine/wire.h"

#include <bit>
#include <stdexcept>

namespace kickbench::engine {

// A new field in TrialOutcome must be encoded below (and this size updated): without it the
// MPI executor would drop the field silently.
static_assert(sizeof(harness::TrialOutcome) == 304, "harness::TrialOutcome changed: encode its new fields");

void WireWriter::Fixed(uint64_t v, int n) {
  for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

void WireWriter::Double(double v) { U64(std::bit_cast<uint64_t>(v)); }

void WireWriter::String(std::string_view s) {
  U32(static_cast<uint32_t>(s.size()));
  bytes_.append(s);
}

uint64_t WireReader::Fixed(int n) {
  if (bytes_.size() - position_ < static_cast<size_t>(n)) {
    throw std::runtime_error(what_ + ": the message ends early (" + std::to_string(bytes_.size()) + " bytes)");
  }
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= uint64_t{static_cast<unsigned char>(bytes_[position_ + i])} << (8 * i);
  position_ += n;
  return v;
}

double WireReader::Double() { return std::bit_cast<double>(U64()); }

std::string WireReader::String() {
  const uint32_t n = U32();
  if (bytes_.size() - position_ < n) {
    throw std::runtime_error(what_ + ": a string of " + std::to_string(n) + " bytes runs past the message's end");
  }
  std::string s(bytes_.substr(position_, n));
  position_ += n;
  return s;
}

namespace {

template <typename Vector>
void PutVector(const Vector& v, WireWriter* out) {
  for (int i = 0; i < v.size(); ++i) out->Double(v[i]);
}

template <typename Vector>
void GetVector(WireReader* in, Vector* v) {
  for (int i = 0; i < v->size(); ++i) (*v)[i] = in->Double();
}

}  // namespace

void EncodeOutcome(const harness::TrialOutcome& o, WireWriter* out) {
  out->String(o.condition);
  out->I32(o.index);
  out->U64(o.seed);
  out->U8(static_cast<uint8_t>(o.status));
  out->U8(o.fell ? 1 : 0);
  PutVector(o.p_WBallStart, out);
  PutVector(o.p_WBallRest, out);
  out->Double(o.distance_m);
  out->Double(o.angle_rad);
  out->Double(o.contact_time_s);
  out->String(o.contact_link);
  out->Double(o.contact_link_speed_m_s);
  PutVector(o.v_WImpactPoint, out);
  out->Double(o.separation_time_s);
  PutVector(o.v_WBallLaunch, out);
  PutVector(o.w_WBallLaunch, out);
  out->Double(o.max_zmp_excursion_m);
  out->Double(o.motion_end_time_s);
  out->Double(o.sim_time_s);
  out->String(o.divergence);
}

harness::TrialOutcome DecodeOutcome(WireReader* in) {
  harness::TrialOutcome o;
  o.condition = in->String();
  o.index = in->I32();
  o.seed = in->U64();
  const uint8_t status = in->U8();
  if (status > static_cast<uint8_t>(harness::TrialStatus::kDiverged)) {
    throw std::runtime_error("trial outcome: status " + std::to_string(status) + " is none of TrialStatus");
  }
  o.status = static_cast<harness::TrialStatus>(status);
  o.fell = in->U8() != 0;
  GetVector(in, &o.p_WBallStart);
  GetVector(in, &o.p_WBallRest);
  o.distance_m = in->Double();
  o.angle_rad = in->Double();
  o.contact_time_s = in->Double();
  o.contact_link = in->String();
  o.contact_link_speed_m_s = in->Double();
  GetVector(in, &o.v_WImpactPoint);
  o.separation_time_s = in->Double();
  GetVector(in, &o.v_WBallLaunch);
  GetVector(in, &o.w_WBallLaunch);
  o.max_zmp_excursion_m = in->Double();
  o.motion_end_time_s = in->Double();
  o.sim_time_s = in->Double();
  o.divergence = in->String();
  return o;
}

}  // namespace kickbench::engine
