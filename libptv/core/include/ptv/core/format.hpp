#pragma once
// Numbers as text: one function for each use, so that the same value reads the
// same in every file, message and figure.
//
//   format_exact(v)      the shortest text that reads back as the same double
//                        (data files, CSV cells, values echoed in messages):
//                        19.049999999999997 stays 19.049999999999997, 0.5 is 0.5
//   format_sig(v, n)     rounded to n significant digits, then the shortest text
//                        of that: titles, summaries, tables;
//                        19.049999999999997 -> 19.05, 24803 -> 24800 (n = 4)
//   format_fixed(v, n)   n decimals (%.nf): aligned columns, z-scores
//
// Not-a-number is "NaN" (gnuplot and pandas read it as missing), infinities
// "inf" and "-inf", in all three.
#include <cstddef>
#include <string>
#include <string_view>

namespace ptv {

std::string format_exact(double v);
std::string format_sig(double v, int significant = 4);
std::string format_fixed(double v, int decimals);

/// The most characters of a value a message quotes.
inline constexpr std::size_t kMaxQuoted = 200;

/// `text` between single quotes for a message, cut to `max` bytes (never inside
/// a UTF-8 sequence) with "... (N more bytes)" after: a 50 MB cell or key makes
/// a message of a few hundred bytes, and says how much was left out.
std::string quoted_text(std::string_view text, std::size_t max = kMaxQuoted);

/// The same without the quotes, for names (keys, sections, columns).
std::string shortened(std::string_view text, std::size_t max = kMaxQuoted);

}  // namespace ptv
