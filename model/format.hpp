#pragma once
// The shortest text that reads back to the same double ("0.001", "1e-08", "-inf", "nan"): for
// messages and files, never std::to_string's fixed "0.001000".
#include <string>

namespace vsopt::model {

std::string FormatShortest(double value);
// A derived number for a message, to 4 significant digits ("816.5", "2.006e+05").
std::string FormatRounded(double value);

}  // namespace vsopt::model
