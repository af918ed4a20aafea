#include "robot_model/toml_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "text/echo.h"

namespace kickbench::robot_model {

namespace {

// The deepest nesting of `text`: the longest chain of dotted key segments and the deepest
// bracket nesting, outside strings and comments. toml++ parses both recursively, so a
// 35,000-level key overflows the stack (issue 20): refused before parsing.
void CheckNesting(const std::string& text, const std::string& source) {
  constexpr int kMaxDepth = 100;
  int line = 1, brackets = 0, dots = 0;
  char quote = 0;
  bool comment = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      dots = 0;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') {
        ++i;
      } else if (c == quote) {
        quote = 0;
      }
      continue;
    }
    if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      comment = true;
    } else if (c == '[' || c == '{') {
      ++brackets;
    } else if (c == ']' || c == '}') {
      --brackets;
    } else if (c == '.' && !(i > 0 && std::isdigit(static_cast<unsigned char>(text[i - 1])) && i + 1 < text.size() &&
                             std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      ++dots;  // a key separator (a decimal point has digits on both sides)
    } else if (c == '=' || c == ',') {
      dots = 0;
    }
    if (brackets > kMaxDepth || dots > kMaxDepth) {
      throw std::invalid_argument(source + ":" + std::to_string(line) + ": invalid TOML: nesting deeper than " +
                                  std::to_string(kMaxDepth) + " levels (keys or brackets)");
    }
  }
}

}  // namespace

toml::table ParseTomlText(const std::string& text, const std::string& source) {
  CheckNesting(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(source + ":" + std::to_string(e.source().begin.line) +
                                ": invalid TOML: " + std::string(e.description()));
  }
}

std::string DescribeTomlNode(const toml::node& node) {
  std::ostringstream out;
  if (node.is_table()) return "a table";
  // Strings (and keys) as the file has them may hold line breaks, terminal escapes or a
  // megabyte: shown escaped and cut short (text/echo.h).
  if (const toml::value<std::string>* s = node.as_string()) return "string " + text::Quote(s->get());
  if (node.is_array()) {
    // toml++ breaks some arrays over several lines (one holding nan, for one); each line
    // break and the indentation around it become one space.
    out << *node.as_array();
    std::string folded;
    bool breaking = false;
    for (const char c : out.str()) {
      if (c == '\n') {
        while (folded.back() == ' ') folded.pop_back();
        breaking = true;
      } else if (!(breaking && c == ' ')) {
        if (breaking) folded += ' ';
        folded += c;
        breaking = false;
      }
    }
    return "an array " + text::Echo(folded);
  }
  out << node.type() << " ";
  node.visit([&out](auto&& v) { out << v; });
  return text::Echo(out.str());
}

TomlTableReader::TomlTableReader(std::string source, const toml::table& table, std::string path)
    : source_(std::move(source)), table_(&table), path_(std::move(path)) {}

std::string TomlTableReader::Dotted(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string TomlTableReader::Where(const toml::node* node) const {
  const auto line = node != nullptr ? node->source().begin.line : table_->source().begin.line;
  return line > 0 ? source_ + ":" + std::to_string(line) : source_;
}

void TomlTableReader::Fail(const std::string& key, const std::string& expected) const {
  const toml::node* node = table_->get(key);
  Fail(key, expected, node != nullptr ? DescribeTomlNode(*node) : std::string("nothing (missing)"));
}

void TomlTableReader::Fail(const std::string& key, const std::string& expected,
                           const std::string& got) const {
  throw std::invalid_argument(Where(table_->get(key)) + ": key '" + text::Echo(Dotted(key)) + "': expected " + expected +
                              ", got " + got);
}

const toml::node& TomlTableReader::Node(const std::string& key) const {
  const toml::node* node = table_->get(key);
  if (node == nullptr) {
    throw std::invalid_argument(Where(nullptr) + ": missing key '" + text::Echo(Dotted(key)) + "'");
  }
  read_.insert(key);
  return *node;
}

double TomlTableReader::Number(const std::string& key) const {
  const toml::node& node = Node(key);
  if (!node.is_floating_point() && !node.is_integer()) Fail(key, "a number");
  // Empty for an integer that no double holds exactly (beyond +-2^53).
  const std::optional<double> v = node.value<double>();
  if (!v) Fail(key, "a number (an integer within +-2^53)");
  if (!std::isfinite(*v)) Fail(key, "a finite number");
  return *v;
}

double TomlTableReader::NumberInRange(const std::string& key, double min, double max) const {
  const double v = Number(key);
  if (!(v >= min && v <= max)) {
    std::ostringstream range;
    if (max == std::numeric_limits<double>::infinity()) {
      range << "a number >= " << min;
    } else {
      range << "a number in [" << min << ", " << max << "]";
    }
    Fail(key, range.str());
  }
  return v;
}

double TomlTableReader::PositiveNumber(const std::string& key) const {
  const double v = Number(key);
  if (!(v > 0)) Fail(key, "a number > 0");
  return v;
}

int64_t TomlTableReader::Integer(const std::string& key, int64_t min, int64_t max) const {
  const toml::node& node = Node(key);
  const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!node.is_integer()) Fail(key, expected);
  const int64_t v = node.value<int64_t>().value();
  if (v < min || v > max) Fail(key, expected);
  return v;
}

bool TomlTableReader::Boolean(const std::string& key) const {
  const toml::node& node = Node(key);
  if (!node.is_boolean()) Fail(key, "true or false");
  return node.value<bool>().value();
}

std::string TomlTableReader::String(const std::string& key) const {
  const toml::node& node = Node(key);
  if (!node.is_string()) Fail(key, "a string");
  return node.value<std::string>().value();
}

std::string TomlTableReader::Choice(const std::string& key, const std::vector<std::string>& choices) const {
  std::string expected;
  for (size_t i = 0; i < choices.size(); ++i) {
    expected += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + ("\"" + choices[i] + "\"");
  }
  const toml::node& node = Node(key);
  if (!node.is_string()) Fail(key, expected);
  const std::string v = node.value<std::string>().value();
  for (const auto& c : choices) {
    if (v == c) return v;
  }
  Fail(key, expected);
}

std::vector<double> TomlTableReader::Numbers(const std::string& key, size_t n) const {
  const std::string expected = "an array of " + std::to_string(n) + " numbers";
  const toml::array* arr = Node(key).as_array();
  if (arr == nullptr || arr->size() != n) Fail(key, expected);
  std::vector<double> v;
  for (const toml::node& x : *arr) {
    if (!x.is_floating_point() && !x.is_integer()) Fail(key, expected);
    const std::optional<double> e = x.value<double>();  // as in Number()
    if (!e || !std::isfinite(*e)) Fail(key, expected);
    v.push_back(*e);
  }
  return v;
}

TomlTableReader TomlTableReader::Table(const std::string& key) const {
  const toml::node& node = Node(key);
  if (!node.is_table()) Fail(key, "a table");
  return TomlTableReader(source_, *node.as_table(), Dotted(key));
}

std::vector<TomlTableReader> TomlTableReader::Tables(const std::string& key) const {
  const toml::node& node = Node(key);
  const toml::array* arr = node.as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) Fail(key, "an array of tables ([[" + Dotted(key) + "]])");
  std::vector<TomlTableReader> out;
  for (size_t i = 0; i < arr->size(); ++i) {
    out.emplace_back(source_, *(*arr)[i].as_table(), Dotted(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

void TomlTableReader::RejectUnknown(const std::set<std::string>& allowed) const {
  for (const auto& [k, node] : *table_) {
    const std::string key(k.str());
    if (allowed.count(key) || read_.count(key)) continue;
    std::set<std::string> known = allowed;
    known.insert(read_.begin(), read_.end());
    std::string list;
    for (const auto& a : known) list += (list.empty() ? "" : ", ") + a;
    throw std::invalid_argument(Where(&node) + ": unknown key '" + text::Echo(Dotted(key)) + "' (expected one of " + list +
                                ")");
  }
}

}  // namespace kickbench::robot_model
