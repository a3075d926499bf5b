// Pieces of one-line error and warning messages: numbers as a person reads them, and text from a
// file or the command line made safe to print.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace scene {

// The shortest form that reads back as the same double ("0.1", "1e+30", "-0"): never the 40
// digits of a fixed-point conversion, and the sign of zero as given.
std::string format_number(double x);

// `x` to 3 significant digits ("3.36", "2.98e-06"), for estimates that more digits would overstate.
std::string format_rounded(double x);

// A byte count with a binary unit, to 3 significant digits ("512 MiB", "2.5 GiB", "1000 KiB").
std::string format_bytes(std::uint64_t bytes);

// `text` with control characters, DEL and bytes that are not valid UTF-8 written as \xNN, so a
// message stays one line and never sends raw bytes to the terminal. Valid UTF-8 is kept.
std::string printable(std::string_view text);

}  // namespace scene
