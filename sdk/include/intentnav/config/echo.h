// Safe echoes of caller input in error messages: messages reach logs and remote consoles of
// (often privileged) firmware, so an echoed value is cut to a few bytes and escaped to
// printable ASCII, and the contents of a file are never quoted beyond a key name.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace intentnav::config {

// Longest part of an input that an error message quotes.
constexpr std::size_t kMaxEchoBytes = 64;

// `text` cut to `max_bytes`, bytes outside printable ASCII written as \xNN (backslash and
// quote escaped too), "..." appended when cut, all in single quotes: 'chair\x00gar...'.
std::string Echo(std::string_view text, std::size_t max_bytes = kMaxEchoBytes);

// `text` with every byte outside printable ASCII escaped as \xNN, cut at `max_bytes` (a
// last line of defence for whole messages at the C boundary).
std::string Printable(std::string_view text, std::size_t max_bytes);

}  // namespace intentnav::config
