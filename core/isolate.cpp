#include "vantage/core/isolate.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <new>

#include "vantage/core/error.h"
#include "vantage/core/memory.h"

// Sanitizer runtimes call their death callback (libFuzzer's writes a crash file) when they find
// an error; the child clears it so that a crash it is isolating is not reported as the tool's.
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

#if defined(__SANITIZE_ADDRESS__)
#define VANTAGE_ISOLATE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VANTAGE_ISOLATE_ASAN 1
#endif
#endif

namespace vantage {

namespace {

constexpr char kResult = 'R', kFailure = 'F';
constexpr size_t kMaxMessage = 4096;

/// Writes all of `bytes` to `fd`; false when the reader went away.
bool writeAll(int fd, const char* bytes, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, bytes, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    bytes += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

/// The child's address-space size now, bytes (VmSize), 0 when unknown.
uint64_t addressSpaceBytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmSize:") {
      uint64_t kb = 0;
      in >> kb;
      return kb * 1024;
    }
    in.ignore(1 << 16, '\n');
  }
  return 0;
}

[[noreturn]] void child(int fd, const std::function<std::string()>& work, unsigned max_seconds) {
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
  for (const int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGXCPU}) std::signal(s, SIG_DFL);
  std::signal(SIGPIPE, SIG_IGN);  // a parent gone away is a failed write, not a signal
  const rlimit cpu{max_seconds, max_seconds};
  setrlimit(RLIMIT_CPU, &cpu);
#ifndef VANTAGE_ISOLATE_ASAN
  // A parser allocating without bound fails with bad_alloc here instead of waking the OOM killer
  // (a sanitizer's shadow memory needs the address space unlimited).
  if (const uint64_t vm = addressSpaceBytes(), free = availableMemoryBytes(); vm > 0 && free > 0) {
    const rlimit as{vm + free, vm + free};
    setrlimit(RLIMIT_AS, &as);
  }
#endif
  std::string out;
  char status = kResult;
  try {
    out = work();
  } catch (const std::bad_alloc&) {
    status = kFailure;
    out = "ran out of memory (the file declares more data than this machine can hold)";
  } catch (const std::exception& e) {
    status = kFailure;
    out = std::string(e.what()).substr(0, kMaxMessage);
  } catch (...) {
    status = kFailure;
    out = "failed";
  }
  const bool ok = writeAll(fd, &status, 1) && writeAll(fd, out.data(), out.size());
  ::close(fd);
  _exit(ok ? 0 : 1);
}

std::string crashText(int wait_status) {
  if (WIFSIGNALED(wait_status)) {
    const int s = WTERMSIG(wait_status);
    if (s == SIGXCPU || s == SIGKILL)
      return "was stopped (" + std::string(strsignal(s)) +
             ": it ran past its time limit or out of memory)";
    return "crashed (" + std::string(strsignal(s)) + ")";
  }
  if (WIFEXITED(wait_status))
    return "crashed (it exited with status " + std::to_string(WEXITSTATUS(wait_status)) +
           " without a result)";
  return "crashed";
}

}  // namespace

std::string runIsolated(const std::string& what, const std::function<std::string()>& work,
                        uint64_t max_bytes, unsigned max_seconds) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw Error(what + " could not be started: " + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(what + " could not be started: " + std::strerror(e));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], work, max_seconds);
  }
  ::close(fds[1]);
  std::string bytes;
  bool too_big = false;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fds[0], buffer, sizeof buffer);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    if (bytes.size() + static_cast<size_t>(r) > max_bytes + 1) {
      too_big = true;
      ::kill(pid, SIGKILL);
      break;
    }
    bytes.append(buffer, static_cast<size_t>(r));
  }
  ::close(fds[0]);
  int wait_status = 0;
  while (::waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
  }
  if (too_big)
    throw Error(what + " produced more than " + bytesText(static_cast<double>(max_bytes)) +
                ", more than such a file can hold");
  const bool exited = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
  if (exited && !bytes.empty() && bytes[0] == kResult) return bytes.substr(1);
  if (exited && !bytes.empty() && bytes[0] == kFailure) throw Error(bytes.substr(1, kMaxMessage));
  throw Error(what + " " + crashText(wait_status) +
              " on this file: the file is malformed; re-export it from the program that made it");
}

}  // namespace vantage
