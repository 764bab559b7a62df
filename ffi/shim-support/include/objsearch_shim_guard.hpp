// objsearch_shim_guard.hpp: the C++ half every objsearch shim shares (C++14, header only).
//
// - `guarded(err, library, body)` runs a shim call's body and turns every exception into a status and a
//   message in `err`, so no exception crosses the C ABI;
// - `fail(status, message)` is how a body reports a problem it detected itself;
// - `ConsoleCapture` redirects the C `stderr` stream and std::cerr into memory while a library call runs (the
//   libraries report most failures by printing and returning false), so that their text ends up in the error
//   message instead of on the terminal. Every shim linked into a process takes the same lock while capturing.

#ifndef OBJSEARCH_SHIM_GUARD_HPP
#define OBJSEARCH_SHIM_GUARD_HPP

#include "objsearch_shim.h"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <new>
#include <sstream>
#include <string>

namespace objsearch_shim {

/// A problem a shim detected itself: thrown inside the shim, turned into an ObjsearchShimError by `guarded`.
struct Failure {
  ObjsearchShimStatus status;
  std::string message;
};

/// Aborts the current shim call with `status` and `message`.
[[noreturn]] inline void fail(ObjsearchShimStatus status, std::string message) {
  throw Failure{status, std::move(message)};
}

/// The console lock: an inline function's static is one object per process, however many shims use it.
inline std::mutex &console_mutex() {
  static std::mutex mutex;
  return mutex;
}

/// Drops ANSI colour sequences, trims each line and joins the non-empty lines with "; ".
inline std::string clean_console_text(const std::string &raw) {
  std::string plain;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] == '\x1b') {
      while (i < raw.size() && raw[i] != 'm') ++i;
      continue;
    }
    plain += raw[i];
  }
  std::string joined;
  std::istringstream lines(plain);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const std::size_t last = line.find_last_not_of(" \t\r");
    if (!joined.empty()) joined += "; ";
    joined += line.substr(first, last - first + 1);
  }
  return joined;
}

/// Redirects the C `stderr` stream and std::cerr into memory for the lifetime of the object.
class ConsoleCapture {
 public:
  ConsoleCapture() : lock_(console_mutex()) {
    saved_stderr_ = stderr;
    memory_ = open_memstream(&buffer_, &size_);
    if (memory_ != nullptr) stderr = memory_;
    saved_cerr_ = std::cerr.rdbuf(cerr_text_.rdbuf());
  }
  ConsoleCapture(const ConsoleCapture &) = delete;
  ConsoleCapture &operator=(const ConsoleCapture &) = delete;
  ~ConsoleCapture() {
    std::cerr.rdbuf(saved_cerr_);
    stderr = saved_stderr_;
    if (memory_ != nullptr) std::fclose(memory_);
    std::free(buffer_);
  }
  /// Everything printed so far, cleaned up; "" when nothing was printed.
  std::string text() {
    std::string raw = cerr_text_.str();
    if (memory_ != nullptr) {
      std::fflush(memory_);
      raw = std::string(buffer_, size_) + raw;
    }
    return clean_console_text(raw);
  }

 private:
  std::lock_guard<std::mutex> lock_;
  FILE *saved_stderr_ = nullptr;
  FILE *memory_ = nullptr;
  char *buffer_ = nullptr;
  std::size_t size_ = 0;
  std::ostringstream cerr_text_;
  std::streambuf *saved_cerr_ = nullptr;
};

/// Fills `err` (when given) and returns the status; allocates nothing, so it cannot throw.
inline int32_t report(ObjsearchShimError *err, ObjsearchShimStatus status, const char *prefix,
                      const char *text) noexcept {
  if (err != nullptr) {
    err->status = status;
    std::snprintf(err->message, OBJSEARCH_SHIM_MESSAGE_LEN, "%s%s", prefix, text);
  }
  return status;
}

/// Runs `body`, turning every exception into a status and a message in `err`: a `Failure` keeps its own, any
/// other std::exception is reported as "<library> exception: <what>" (without the ": " some libraries put first).
template <typename Body>
int32_t guarded(ObjsearchShimError *err, const char *library, Body body) noexcept {
  try {
    body();
    return report(err, OBJSEARCH_SHIM_OK, "", "");
  } catch (const Failure &failure) {
    return report(err, failure.status, "", failure.message.c_str());
  } catch (const std::bad_alloc &) {
    return report(err, OBJSEARCH_SHIM_INTERNAL, "out of memory", "");
  } catch (const std::exception &e) {
    const char *what = e.what();
    while (*what == ':' || *what == ' ') ++what;
    char prefix[64];
    std::snprintf(prefix, sizeof prefix, "%s exception: ", library);
    return report(err, OBJSEARCH_SHIM_LIBRARY, prefix, what);
  } catch (...) {
    return report(err, OBJSEARCH_SHIM_INTERNAL, "unknown C++ exception", "");
  }
}

}  // namespace objsearch_shim

#endif
