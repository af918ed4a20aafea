// Input shown in one-line error messages: whatever a file or an option holds (a 1 MB cell, a
// string with line breaks or terminal escapes, 1e308), echoed so that the message stays one
// short line and prints nothing a terminal would act on.
//
//   Echo("abc")        -> abc          Quote("abc") -> 'abc'
//   Echo("a\nb\x1b[")  -> a\nb\x1b[    (control characters escaped: \n \r \t, else \xNN)
//   Echo(1 MB of '9')  -> 999...999 (60 of them) "... (1000000 bytes)"
//   Number(1e300)      -> 1e+300       Number(0.1) -> 0.1       Number(3) -> 3
// Bytes of UTF-8 beyond ASCII are kept (names may be non-English); a cut never splits one
// character. Pure functions, thread-safe.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace kickbench::text {

// At most this many bytes of the input are shown (before escaping).
inline constexpr size_t kEchoMaxBytes = 60;

// `value` with control characters escaped, cut after kEchoMaxBytes with "... (N bytes)".
std::string Echo(std::string_view value);
// `value` with control characters escaped as in Echo, not cut: a whole message on one line.
std::string OneLine(std::string_view value);
// Echo(value) in single quotes.
std::string Quote(std::string_view value);
// The shortest text that reads back as exactly `value` ("%g"-like: 1e+300, 0.1, -2.5, nan, inf),
// never the 309 digits of fixed point.
std::string Number(double value);

}  // namespace kickbench::text
