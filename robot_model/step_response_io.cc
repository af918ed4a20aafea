// Step-response CSV reader and writer. See step_response_io.h.
#include "robot_model/step_response_io.h"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "text/echo.h"
#include "text/input_file.h"

namespace kickbench::robot_model {
namespace {

constexpr std::array<std::string_view, 5> kColumns = {"joint", "step_id", "t_s", "command_rad",
                                                      "measured_rad"};
constexpr std::string_view kHeader = "joint,step_id,t_s,command_rad,measured_rad";
enum Column { kJoint, kStepId, kTime, kCommand, kMeasured };

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(Trim(line.substr(start)));
      return fields;
    }
    fields.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

std::string FormatNumber(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

class Parser {
 public:
  Parser(const std::string& source, const StepResponseReadOptions& options)
      : source_(source), options_(options) {}

  [[noreturn]] void Fail(int line, const std::string& what) const {
    if (line > 0) {
      throw std::invalid_argument("step responses " + source_ + ":" + std::to_string(line) +
                                  ": " + what);
    }
    throw std::invalid_argument("step responses " + source_ + ": " + what);
  }

  std::vector<StepResponse> Parse(const std::string& text) {
    std::istringstream in(text);
    std::string raw;
    int line_number = 0;
    bool have_header = false;
    std::array<int, kColumns.size()> index{};  // field index of each column
    std::size_t num_fields = 0;
    while (std::getline(in, raw)) {
      ++line_number;
      const std::string_view line = Trim(raw);
      if (line.empty() || line.front() == '#') continue;
      const std::vector<std::string_view> fields = SplitFields(line);
      if (!have_header) {
        ParseHeader(fields, line_number, index);
        num_fields = fields.size();
        have_header = true;
        continue;
      }
      if (fields.size() != num_fields) {
        Fail(line_number, "expected " + std::to_string(num_fields) + " fields (" +
                              std::string(kHeader) + "), got " + std::to_string(fields.size()));
      }
      ParseRow(fields, index, line_number);
    }
    if (!have_header) {
      Fail(0, "expected a header row '" + std::string(kHeader) + "', got no data");
    }
    if (responses_.empty()) {
      Fail(0, "expected at least one step response, got only a header");
    }
    for (const StepResponse& r : responses_) {
      if (static_cast<int>(r.t_s.size()) < options_.min_samples) {
        Fail(r.first_line, "step response " + r.joint + "/" + std::to_string(r.step_id) +
                               " has " + std::to_string(r.t_s.size()) +
                               " samples, expected at least " +
                               std::to_string(options_.min_samples));
      }
    }
    return std::move(responses_);
  }

 private:
  void ParseHeader(const std::vector<std::string_view>& fields, int line,
                   std::array<int, kColumns.size()>& index) const {
    index.fill(-1);
    for (std::size_t f = 0; f < fields.size(); ++f) {
      int column = -1;
      for (std::size_t c = 0; c < kColumns.size(); ++c) {
        if (fields[f] == kColumns[c]) column = static_cast<int>(c);
      }
      if (column < 0) {
        Fail(line, "header: unknown column " + text::Quote(fields[f]) + " (expected " +
                       std::string(kHeader) + ")");
      }
      if (index[column] >= 0) {
        Fail(line, "header: column " + text::Quote(fields[f]) + " appears twice");
      }
      index[column] = static_cast<int>(f);
    }
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      if (index[c] < 0) {
        Fail(line, "header is missing column '" + std::string(kColumns[c]) + "' (expected " +
                       std::string(kHeader) + ")");
      }
    }
  }

  double ParseNumber(std::string_view text, Column column, int line) const {
    double value = 0.0;
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    if (!text.empty() && text.front() == '+') ++begin;
    const auto result = std::from_chars(begin, end, value);
    if (text.empty() || result.ec != std::errc() || result.ptr != end) {
      Fail(line, "column '" + std::string(kColumns[column]) + "': expected a number, got " +
                     text::Quote(text));
    }
    if (!std::isfinite(value)) {
      Fail(line, "column '" + std::string(kColumns[column]) + "': expected a finite number, got " +
                     text::Quote(text));
    }
    return value;
  }

  void ParseRow(const std::vector<std::string_view>& fields,
                const std::array<int, kColumns.size()>& index, int line) {
    const std::string_view joint = fields[index[kJoint]];
    bool joint_ok = !joint.empty();
    for (const char c : joint) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '_';
      joint_ok = joint_ok && ok;
    }
    if (!joint_ok) {
      Fail(line, "column 'joint': expected a joint name of letters, digits and '_', got " +
                     text::Quote(joint));
    }
    const std::string_view id_text = fields[index[kStepId]];
    int step_id = -1;
    const auto id_result =
        std::from_chars(id_text.data(), id_text.data() + id_text.size(), step_id);
    if (id_text.empty() || id_result.ec != std::errc() ||
        id_result.ptr != id_text.data() + id_text.size() || step_id < 0) {
      Fail(line, "column 'step_id': expected an integer >= 0, got " + text::Quote(id_text));
    }
    const double t = ParseNumber(fields[index[kTime]], kTime, line);
    const double command = ParseNumber(fields[index[kCommand]], kCommand, line);
    const double measured = ParseNumber(fields[index[kMeasured]], kMeasured, line);

    const auto key = std::make_pair(std::string(joint), step_id);
    auto it = lookup_.find(key);
    if (it == lookup_.end()) {
      it = lookup_.emplace(key, responses_.size()).first;
      StepResponse r;
      r.joint = key.first;
      r.step_id = step_id;
      r.first_line = line;
      responses_.push_back(std::move(r));
    }
    StepResponse& r = responses_[it->second];
    const std::string name = r.joint + "/" + std::to_string(step_id);
    const double dt = options_.period_s;
    if (r.t_s.empty()) {
      if (std::abs(t) > 0.2 * dt) {
        Fail(line, "step response " + name + ": expected the first sample at t_s = 0, got " +
                       FormatNumber(t));
      }
    } else {
      const double previous = r.t_s.back();
      if (!(t > previous)) {
        Fail(line, "step response " + name + ": t_s must increase, got " + FormatNumber(t) +
                       " after " + FormatNumber(previous));
      }
      const double spacing = t - previous;
      if (spacing < 0.8 * dt || spacing > 1.2 * dt) {
        Fail(line, "step response " + name + ": expected samples " + FormatNumber(dt) +
                       " s apart (+-20 %), got " + FormatNumber(t) + " after " +
                       FormatNumber(previous));
      }
    }
    r.t_s.push_back(t);
    r.command_rad.push_back(command);
    r.measured_rad.push_back(measured);
  }

  std::string source_;
  StepResponseReadOptions options_;
  std::vector<StepResponse> responses_;
  std::map<std::pair<std::string, int>, std::size_t> lookup_;
};

}  // namespace

std::vector<StepResponse> ParseStepResponses(const std::string& text, const std::string& source,
                                             const StepResponseReadOptions& options) {
  return Parser(source, options).Parse(text);
}

std::vector<StepResponse> ReadStepResponses(const std::string& path,
                                            const StepResponseReadOptions& options) {
  const std::string label = "step responses " + path;
  return ParseStepResponses(text::ReadInputFile(path, label, label + ": expected a readable file, could not open it"), path,
                            options);
}

void WriteStepResponses(std::ostream& out, std::span<const StepResponse> responses,
                        std::span<const std::string> context_lines) {
  for (const std::string& line : context_lines) out << "# " << line << "\n";
  out << kHeader << "\n";
  for (const StepResponse& r : responses) {
    for (std::size_t i = 0; i < r.t_s.size(); ++i) {
      out << r.joint << ',' << r.step_id << ',' << FormatNumber(r.t_s[i]) << ','
          << FormatNumber(r.command_rad[i]) << ',' << FormatNumber(r.measured_rad[i]) << "\n";
    }
  }
}

void WriteStepResponsesFile(const std::string& path, std::span<const StepResponse> responses,
                            std::span<const std::string> context_lines) {
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    throw std::invalid_argument("step responses " + path +
                                ": expected a writable path, could not create it");
  }
  WriteStepResponses(out, responses, context_lines);
  if (!out) {
    throw std::invalid_argument("step responses " + path + ": write failed");
  }
}

}  // namespace kickbench::robot_model
