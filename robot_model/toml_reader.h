// Reading TOML input files with errors a user can act on: every value is read through a
// TomlTableReader that checks its type and range and, when it is wrong, throws
// std::invalid_argument with one line naming the file, the line, the dotted key, what was
// expected and what arrived:
//   experiments/table3.toml:7: key 'suite.trials': expected an integer in [1, 100000], got integer -3
// Missing required keys and keys the format does not know are errors as well. Used for the
// experiment suites (apps/suite.h), the robot sidecar (robot_model.h), the PT2 parameter
// tables (pt2_parameters_io.h) and the key-frame kick (kickstack/keyframe_kick.h); toml++ does
// the parsing.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace kickbench::robot_model {

// Parses `text` (named `source` in messages); a syntax error becomes one line "source:line:
// invalid TOML: ...".
toml::table ParseTomlText(const std::string& text, const std::string& source);

// How a node is shown in messages, on one line: `integer -3`, `string '30'`, `a table`,
// `an array [ 1, 2 ]`.
std::string DescribeTomlNode(const toml::node& node);

// A reader records the keys read through it (Node and every getter below), which makes it
// unsafe to share between threads; copies record their own.
class TomlTableReader {
 public:
  // `path` is the dotted key of `table` itself ("" for the root).
  TomlTableReader(std::string source, const toml::table& table, std::string path = "");

  bool Has(const std::string& key) const { return table_->contains(key); }
  // The node of a required key (missing: an error).
  const toml::node& Node(const std::string& key) const;

  // Finite; integers are accepted within +-2^53 (those a double holds exactly).
  double Number(const std::string& key) const;
  // In [min, max]; with max = +infinity the message reads "a number >= min".
  double NumberInRange(const std::string& key, double min, double max) const;
  double PositiveNumber(const std::string& key) const;  // finite and > 0
  int64_t Integer(const std::string& key, int64_t min, int64_t max) const;
  bool Boolean(const std::string& key) const;
  std::string String(const std::string& key) const;
  // A string that must be one of `choices`.
  std::string Choice(const std::string& key, const std::vector<std::string>& choices) const;
  // An array of exactly `n` finite numbers (integers as in Number).
  std::vector<double> Numbers(const std::string& key, size_t n) const;
  TomlTableReader Table(const std::string& key) const;
  // A non-empty array of tables ([[key]] blocks; `key = []` is an error); messages name the
  // elements key[0], key[1], ...
  std::vector<TomlTableReader> Tables(const std::string& key) const;

  // Every key of the table must be in `allowed` or have been read through this reader, else
  // "unknown key ... (expected one of ...)". Called after the reads with no `allowed`, it
  // rejects exactly the keys nobody read; called first, it checks against a fixed list.
  void RejectUnknown(const std::set<std::string>& allowed = {}) const;

  // Throws the one-line error for `key` (whose node may be absent): "expected <expected>,
  // got <what the file has>".
  [[noreturn]] void Fail(const std::string& key, const std::string& expected) const;
  // The same with `got` in place of the node's value, for checks that look further than one
  // value (a value against another file, a table that lacks entries).
  [[noreturn]] void Fail(const std::string& key, const std::string& expected,
                         const std::string& got) const;

  std::string Dotted(const std::string& key) const;
  const std::string& source() const { return source_; }
  const toml::table& table() const { return *table_; }

 private:
  std::string Where(const toml::node* node) const;

  std::string source_;
  const toml::table* table_;
  std::string path_;
  mutable std::set<std::string> read_;  // keys read through Node()
};

}  // namespace kickbench::robot_model
