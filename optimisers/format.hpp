#pragma once
// Numbers as text, two ways: the shortest text that reads back to the same double (messages,
// options, anything a program may read back: never std::to_string's "0.001000"), and a fixed
// number of significant digits for reports people read.
#include <string>

namespace vsopt::optimisers {

std::string FormatShortest(double value);  // "0.001", "1e-08", "-inf", "nan"
// printf's %.<digits>g: FormatSignificant(1.0 / 3.0, 4) is "0.3333".
std::string FormatSignificant(double value, int digits);

}  // namespace vsopt::optimisers
