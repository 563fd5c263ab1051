#pragma once

// The text of a windIO file as the reader turns it into messages and
// numbers (windio.cc).

#include <string>
#include <string_view>

namespace bladepath {

// Text with every byte outside printable ASCII as \xHH: a message stays one
// readable line whatever the file holds (binary data, stray control bytes).
std::string Printable(const std::string& text);

// A YAML scalar's text as a number, as yaml-cpp 0.7's convert<double> reads
// it: the whole text, bar trailing white space, a decimal number as
// std::istream reads one (an optional sign, no hexadecimal, no overflow),
// or one of YAML's .inf/.nan spellings. Correctly rounded, as strtod. These
// rules keep the values of the files results/ was made from. False when
// the text is no number; v may then hold anything.
bool DecodeNumber(std::string_view text, double& v);

}  // namespace bladepath
