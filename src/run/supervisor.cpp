// echorig run: process supervisor (see supervisor.hpp).
#include "echorig/run/supervisor.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace echorig::run {

std::string ExitInfo::describe() const {
  if (exited) return "exit " + std::to_string(code);
  if (signaled) {
    const char* n = strsignal(signal);
    return std::string("killed by signal ") + std::to_string(signal) + (n ? std::string(" (") + n + ")" : "");
  }
  return "running";
}

namespace {

// The child's side of spawn(), between fork and exec: async-signal-safe
// calls only (we may have threads).
[[noreturn]] void exec_child(int log_fd, int errfd, pid_t parent, int max_fd, char** argv,
                             char** envp) {
  // ---- child
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);  // parent already gone
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = SIG_DFL;
  for (int sig : {SIGINT, SIGTERM, SIGPIPE, SIGCHLD, SIGHUP, SIGQUIT}) ::sigaction(sig, &sa, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  if (log_fd >= 0) {
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
  }
  const int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
  // Close every inherited descriptor (echorig's LCM sockets above all: a
  // child must not look subscribed because it holds our socket) except the
  // exec-error pipe, which is close-on-exec anyway.
  const unsigned keep = static_cast<unsigned>(errfd);
  if (::syscall(SYS_close_range, keep + 1u, ~0u, 0u) == 0) {
    if (keep > 3) ::syscall(SYS_close_range, 3u, keep - 1u, 0u);
  } else {  // kernel < 5.9
    for (int fd = 3; fd < max_fd; ++fd) {
      if (fd != errfd) ::close(fd);
    }
  }
  ::execve(argv[0], argv, envp);
  const int e = errno;
  ssize_t w = ::write(errfd, &e, sizeof e);
  (void)w;
  ::_exit(127);
}

// environ with the spec's variables added or replaced.
std::vector<std::string> environment_of(const ChildSpec& spec) {
  std::vector<std::string> env_store;
  for (char** e = environ; e && *e; ++e) {
    std::string kv(*e);
    const auto eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    if (spec.env.count(key) == 0) env_store.push_back(kv);
  }
  for (const auto& [k, v] : spec.env) env_store.push_back(k + "=" + v);
  return env_store;
}

// The child's log file (-1: none); throws when it cannot be opened.
int open_log(const ChildSpec& spec) {
  int log_fd = -1;
  if (!spec.log_path.empty()) {
    log_fd = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      throw std::runtime_error(spec.name + ": cannot open log " + spec.log_path + ": " +
                               std::strerror(errno));
    }
  }
  return log_fd;
}

// What the child wrote to the exec-error pipe (nothing: exec worked).
ssize_t read_exec_errno(int fd, int& child_errno) {
  ssize_t n;
  do {
    n = ::read(fd, &child_errno, sizeof child_errno);
  } while (n < 0 && errno == EINTR);
  ::close(fd);
  return n;
}

}  // namespace

Supervisor::~Supervisor() { stop_all(); }

Supervisor::Child* Supervisor::find(const std::string& name) {
  for (auto& c : children_) {
    if (c.name == name) return &c;
  }
  return nullptr;
}
const Supervisor::Child* Supervisor::find(const std::string& name) const {
  for (const auto& c : children_) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

pid_t Supervisor::spawn(const ChildSpec& spec) {
  if (spec.argv.empty()) throw std::runtime_error(spec.name + ": empty command line");
  if (find(spec.name) != nullptr) throw std::runtime_error(spec.name + ": already started");

  // Everything the child needs is prepared before fork(): between fork and
  // exec only async-signal-safe calls are made (we may have threads).
  std::vector<char*> argv;
  for (const auto& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  std::vector<std::string> env_store = environment_of(spec);
  std::vector<char*> envp;
  for (auto& s : env_store) envp.push_back(s.data());
  envp.push_back(nullptr);

  const int log_fd = open_log(spec);
  int errpipe[2];
  if (::pipe2(errpipe, O_CLOEXEC) != 0) {
    if (log_fd >= 0) ::close(log_fd);
    throw std::runtime_error(spec.name + ": pipe: " + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  const long open_max = ::sysconf(_SC_OPEN_MAX);
  const int max_fd = open_max > 0 && open_max < 65536 ? static_cast<int>(open_max) : 65536;
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(errpipe[0]);
    ::close(errpipe[1]);
    if (log_fd >= 0) ::close(log_fd);
    throw std::runtime_error(spec.name + ": fork: " + std::strerror(e));
  }
  if (pid == 0) exec_child(log_fd, errpipe[1], parent, max_fd, argv.data(), envp.data());
  // ---- parent
  ::setpgid(pid, pid);  // also here, so the group exists before we signal it
  ::close(errpipe[1]);
  if (log_fd >= 0) ::close(log_fd);
  int child_errno = 0;
  const ssize_t n = read_exec_errno(errpipe[0], child_errno);
  if (n == static_cast<ssize_t>(sizeof child_errno)) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    throw std::runtime_error(spec.name + ": cannot execute " + spec.argv[0] + ": " +
                             std::strerror(child_errno));
  }
  Child c;
  c.name = spec.name;
  c.pid = pid;
  c.running = true;
  children_.push_back(c);
  return pid;
}

void Supervisor::reap(Child& c, int status) {
  c.running = false;
  if (WIFEXITED(status)) {
    c.info.exited = true;
    c.info.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    c.info.signaled = true;
    c.info.signal = WTERMSIG(status);
  }
  // The child's group may still hold grandchildren: make sure they go too.
  ::kill(-c.pid, SIGKILL);
}

std::vector<std::string> Supervisor::poll() {
  std::vector<std::string> ended;
  for (auto& c : children_) {
    if (!c.running) continue;
    int status = 0;
    const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) {
      reap(c, status);
      ended.push_back(c.name);
    } else if (r < 0 && errno == ECHILD) {
      c.running = false;
      ended.push_back(c.name);
    }
  }
  return ended;
}

bool Supervisor::running(const std::string& name) const {
  const Child* c = find(name);
  return c != nullptr && c->running;
}
bool Supervisor::known(const std::string& name) const { return find(name) != nullptr; }
pid_t Supervisor::pid(const std::string& name) const {
  const Child* c = find(name);
  return c ? c->pid : -1;
}
std::optional<ExitInfo> Supervisor::exit_info(const std::string& name) const {
  const Child* c = find(name);
  if (c == nullptr || c->running) return std::nullopt;
  return c->info;
}

bool Supervisor::wait_exit(const std::string& name, double timeout_s) {
  Child* c = find(name);
  if (c == nullptr) return true;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (c->running) {
    int status = 0;
    const pid_t r = ::waitpid(c->pid, &status, WNOHANG);
    if (r == c->pid) {
      reap(*c, status);
      break;
    }
    if (r < 0 && errno == ECHILD) {
      c->running = false;
      break;
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
    // Short: a child that exits by itself usually does so within this.
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return true;
}

bool Supervisor::stop(const std::string& name, double grace_s) {
  Child* c = find(name);
  if (c == nullptr || !c->running) return true;
  ::kill(-c->pid, SIGTERM);
  if (wait_exit(name, grace_s)) return true;
  ::kill(-c->pid, SIGKILL);
  ::kill(c->pid, SIGKILL);
  wait_exit(name, 5.0);
  return false;
}

void Supervisor::stop_all(double grace_s) {
  for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
    if (it->running) stop(it->name, grace_s);
  }
}

std::vector<std::string> Supervisor::names() const {
  std::vector<std::string> n;
  for (const auto& c : children_) n.push_back(c.name);
  return n;
}

// ---------------------------------------------------------------- /proc
namespace {

// Inodes of UDP sockets bound to `port` (any local address), from the
// kernel's tables.
std::set<unsigned long> udp_inodes_on_port(int port) {
  std::set<unsigned long> inodes;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string sl, local, remote, st, txrx, trtm, retr, uid, timeout;
      unsigned long inode = 0;
      if (!(ls >> sl >> local >> remote >> st >> txrx >> trtm >> retr >> uid >> timeout >> inode)) {
        continue;
      }
      const auto colon = local.rfind(':');
      if (colon == std::string::npos) continue;
      const long p = std::strtol(local.c_str() + colon + 1, nullptr, 16);
      if (p == port) inodes.insert(inode);
    }
  }
  return inodes;
}

}  // namespace

bool process_has_udp_port(pid_t pid, int port) {
  const auto inodes = udp_inodes_on_port(port);
  if (inodes.empty()) return false;
  const std::string dir = "/proc/" + std::to_string(pid) + "/fd";
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return false;
  bool found = false;
  while (dirent* e = ::readdir(d)) {
    if (e->d_name[0] == '.') continue;
    char target[128];
    const std::string link = dir + "/" + e->d_name;
    const ssize_t n = ::readlink(link.c_str(), target, sizeof target - 1);
    if (n <= 0) continue;
    target[n] = '\0';
    unsigned long inode = 0;
    if (std::sscanf(target, "socket:[%lu]", &inode) == 1 && inodes.count(inode)) {
      found = true;
      break;
    }
  }
  ::closedir(d);
  return found;
}

bool udp_port_free(int port) { return udp_inodes_on_port(port).empty(); }

std::string self_exe_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  buf[n] = '\0';
  std::string p(buf);
  const auto slash = p.rfind('/');
  return slash == std::string::npos ? "" : p.substr(0, slash);
}

}  // namespace echorig::run
