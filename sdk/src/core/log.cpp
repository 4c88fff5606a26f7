#include "intentnav/core/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace intentnav {
namespace {

std::mutex& SinkMutex() {
  static std::mutex mutex;
  return mutex;
}
LogSink& Sink() {
  static LogSink sink;
  return sink;
}
std::atomic<int> g_min_level{static_cast<int>(LogLevel::kWarn)};

const char* LevelName(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "debug";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kWarn:
      return "warn";
    case LogLevel::kError:
      return "error";
  }
  return "?";
}

}  // namespace

void SetLogSink(LogSink sink, LogLevel min_level) {
  std::lock_guard<std::mutex> lock(SinkMutex());
  Sink() = std::move(sink);
  g_min_level.store(static_cast<int>(min_level));
}

bool LogEnabled(LogLevel level) { return static_cast<int>(level) >= g_min_level.load(); }

void Log(LogLevel level, const std::string& message) {
  if (!LogEnabled(level)) return;
  std::lock_guard<std::mutex> lock(SinkMutex());
  if (Sink()) {
    // A throwing host sink must not unwind through the core.
    try {
      Sink()(level, message);
    } catch (...) {
    }
    return;
  }
  std::fprintf(stderr, "[intentnav %s] %s\n", LevelName(level), message.c_str());
}

}  // namespace intentnav
