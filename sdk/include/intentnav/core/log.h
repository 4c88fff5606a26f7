// Process-wide log routing. The host installs one sink (the C API's log callback); the
// default sink writes to stderr. Sinks run on the thread that logs.
#pragma once

#include <functional>
#include <string>

namespace intentnav {

enum class LogLevel : int { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

using LogSink = std::function<void(LogLevel, const std::string&)>;

// Replaces the sink; an empty function restores the stderr default. Messages below
// min_level are dropped before formatting reaches the sink.
void SetLogSink(LogSink sink, LogLevel min_level);
void Log(LogLevel level, const std::string& message);
bool LogEnabled(LogLevel level);

}  // namespace intentnav
