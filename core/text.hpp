#pragma once
// Numbers as text, the same on every standard library: read with strtod in the "C" locale's
// format, written as the shortest %g text that reads back to the same double.
#include <string>
#include <vector>

namespace rlnav {

// The shortest of %.6g, %.10g, %.15g, %.16g, %.17g that reads back as v.
std::string shortest_text(double v);

// Missing values, one spelling per format (docs/formats.md#run-results): an empty CSV field, JSON null
// (at the caller), "-" in Markdown. These print a finite v with printf's `format`, else that.
std::string csv_number(double v, const char* format = "%.9g");
std::string md_number(double v, const char* format = "%.3f");

// A finite decimal number (optional sign, digits, point, exponent; no hex, inf, nan, spaces).
// Values too small for a normal double (denormals, 1e-400) are numbers: they read as the nearest
// double, and the caller's range check names them. On failure `why` says what the text is:
// "not a number" or "out of range (beyond +-1.8e308)".
bool parse_double(const std::string& text, double& out, std::string& why);

// The offset of the first byte that is not well-formed UTF-8 (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF, no cut sequence), or std::string::npos. XML parsers that
// skip a multi-byte character by its lead byte read past the end of a cut one (TinyXML 2.6, under
// urdfdom, did: fuzz_urdf), so text goes to them only once this holds.
std::size_t invalid_utf8_at(const std::string& text);

// The candidate closest to `word` by edit distance (insertions, deletions, substitutions and
// swaps of neighbours), when it is close enough to be a typo (at most a third of the word's
// length, and at least 1); "" otherwise. For "did you mean" in messages.
std::string closest_word(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace rlnav
