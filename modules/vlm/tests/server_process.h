// A server the VLM tests talk to as a real process on 127.0.0.1: started with fork/exec,
// its endpoint read from the first line it prints ("... listening on http://HOST:PORT/v1"),
// killed (SIGKILL) and reaped by the destructor or Kill().
#pragma once

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace intentnav::vlm::testing {

class ServerProcess {
 public:
  // argv[0] is the program's path. Waits up to `wait_ms` for the line; false if none came.
  bool Start(const std::vector<std::string>& argv, int wait_ms = 60000) {
    int out[2];
    if (pipe(out) != 0) return false;
    pid_ = fork();
    if (pid_ < 0) return false;
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    close(out[1]);
    std::string line;
    pollfd p{out[0], POLLIN, 0};
    while (line.find('\n') == std::string::npos && poll(&p, 1, wait_ms) > 0) {
      char buf[256];
      const ssize_t n = read(out[0], buf, sizeof buf);
      if (n <= 0) break;
      line.append(buf, static_cast<std::size_t>(n));
    }
    close(out[0]);
    const std::size_t at = line.find("http://");
    const std::size_t end = line.find('\n', at);
    if (at == std::string::npos || end == std::string::npos) return false;
    endpoint_ = line.substr(at, end - at);
    return true;
  }

  void Kill() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }

  ~ServerProcess() { Kill(); }

  const std::string& endpoint() const { return endpoint_; }

 private:
  pid_t pid_ = -1;
  std::string endpoint_;
};

// An endpoint on which nothing listens: one a server was given by the system, then killed.
inline std::string DeadEndpoint(const std::string& python, const std::string& script) {
  ServerProcess p;
  if (!p.Start({python, script, "--mode", "ok"})) return "http://127.0.0.1:9/v1";
  const std::string e = p.endpoint();
  p.Kill();
  return e;
}

}  // namespace intentnav::vlm::testing
