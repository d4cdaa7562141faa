#include "fdi/core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <random>
#include <thread>
#include <utility>

#include "fdi/core/input_error.h"

namespace fdi {
namespace {

namespace fs = std::filesystem;

// ---- temporary paths the signal handler removes ------------------------------------------------
// A slot is free (0), being filled (1) or holds a path to unlink (2). The handler reads only these
// fixed buffers and calls only unlink, sigaction and raise (async-signal-safe).
constexpr std::size_t kPathMax = 4096;
std::array<std::array<char, kPathMax>, kMaxPendingOutputs> g_paths{};
std::array<std::atomic<int>, kMaxPendingOutputs> g_state{};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free flags");
constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (std::size_t i = 0; i < kMaxPendingOutputs; ++i)
    if (g_state[i].load() == 2) ::unlink(g_paths[i].data());
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

void install_signal_handlers_once() {
  static const bool installed = [] {
    for (int sig : kSignals) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0) continue;
      if (old.sa_handler != SIG_DFL) continue;  // ignored (nohup) or the program's own: left alone
      struct sigaction sa {};
      sa.sa_handler = remove_temporaries_and_reraise;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
    return true;
  }();
  (void)installed;
}

int claim_slot(const std::string& tmp, const std::string& path) {
  if (tmp.size() >= kPathMax) throw InputError(path, "", "the path is too long");
  for (std::size_t i = 0; i < kMaxPendingOutputs; ++i) {
    int expected = 0;
    if (g_state[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(g_paths[i].data(), tmp.c_str(), tmp.size() + 1);
      g_state[i].store(2);
      return static_cast<int>(i);
    }
  }
  throw InputError(path, "", "more than " + std::to_string(kMaxPendingOutputs) + " outputs pending at once");
}

void release_slot(int slot, bool unlink_it) {
  if (slot < 0) return;
  const auto i = static_cast<std::size_t>(slot);
  if (unlink_it) ::unlink(g_paths[i].data());
  g_state[i].store(0);
}

const char* slot_path(int slot) { return g_paths[static_cast<std::size_t>(slot)].data(); }

// Blocks the signals above for a scope (the commit phase is not interrupted half-way).
class BlockSignals {
 public:
  BlockSignals() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : kSignals) sigaddset(&s, sig);
    ::pthread_sigmask(SIG_BLOCK, &s, &old_);
  }
  ~BlockSignals() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  BlockSignals(const BlockSignals&) = delete;
  BlockSignals& operator=(const BlockSignals&) = delete;

 private:
  sigset_t old_;
};

// ---- inputs ------------------------------------------------------------------------------------
struct InputFile {
  std::string path;
  dev_t dev;
  ino_t ino;
};
std::vector<InputFile>& inputs() {
  static std::vector<InputFile> v;
  return v;
}

std::string errno_text(int e) { return std::strerror(e); }

fs::path directory_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }

int& document_fd() {
  static int fd = STDOUT_FILENO;
  return fd;
}

OutputSet*& active_set() {
  static OutputSet* s = nullptr;
  return s;
}

bool is_stdout(const std::string& path) { return path == "-"; }

// Writes all of `text` to `fd`; false with errno set on failure.
bool write_all(int fd, std::string_view text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);  // best effort: some file systems refuse fsync on a directory
  ::close(fd);
}

// One generator per thread (two threads may write at once: the Python module releases the GIL
// around writes), seeded from the random device and the thread's id.
std::string random_suffix() {
  thread_local std::mt19937_64 gen{std::random_device{}() ^
                                   static_cast<std::uint64_t>(std::hash<std::thread::id>{}(std::this_thread::get_id()))};
  static const char* const alphabet = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::string s(6, 'x');
  for (char& c : s) c = alphabet[gen() % 62];
  return s;
}

// The temporary's name in the target's directory; long names shortened to stay under NAME_MAX.
std::string temporary_name(const fs::path& target, const char* kind) {
  std::string name = target.filename().string();
  if (name.size() > 160) name.resize(160);
  return (directory_of(target) / ("." + name + "." + kind + "." + std::to_string(::getpid()) + "." + random_suffix())).string();
}

// The same directory entry: the directories' canonical forms and the names equal ("-" only "-").
bool same_place(const std::string& a, const std::string& b) {
  if (is_stdout(a) || is_stdout(b)) return a == b;
  std::error_code ea, eb;
  const fs::path da = fs::weakly_canonical(directory_of(a), ea), db = fs::weakly_canonical(directory_of(b), eb);
  if (ea || eb) return a == b;
  return da == db && fs::path(a).filename() == fs::path(b).filename();
}

}  // namespace

// ---- public ------------------------------------------------------------------------------------
void register_input(const std::string& path) {
  if (path.empty() || is_stdout(path)) return;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;
  for (const auto& in : inputs())
    if (in.dev == st.st_dev && in.ino == st.st_ino) return;
  inputs().push_back({path, st.st_dev, st.st_ino});
}

void clear_inputs() { inputs().clear(); }

std::string resolve_output_path(const std::string& path) {
  fs::path p(path);
  for (int depth = 0; depth < 40; ++depth) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p.string();
    std::error_code ec;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw InputError(path, "", "cannot read the symbolic link: " + ec.message());
    p = link.is_absolute() ? link : directory_of(p) / link;
  }
  throw InputError(path, "", "too many levels of symbolic links");
}

void validate_output_path(const std::string& path) {
  if (path.empty()) throw InputError("", "", "an output path is empty");
  if (is_stdout(path)) return;
  const fs::path target(resolve_output_path(path));
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw InputError(path, "", "is a directory, not a file to write");
    if (!S_ISREG(st.st_mode))
      throw InputError(path, "", "is not a regular file (a FIFO, device or socket): fdi writes regular files, or - for standard output");
    for (const auto& in : inputs())
      if (in.dev == st.st_dev && in.ino == st.st_ino)
        throw InputError(path, "", "is an input of this command (" + in.path + "): refusing to overwrite it; write to another file");
  } else if (errno != ENOENT) {
    throw InputError(path, "", "cannot write: " + errno_text(errno));
  }
  const fs::path dir = directory_of(target);
  struct stat ds {};
  if (::stat(dir.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode)) throw InputError(path, "", "the directory does not exist");
  if (::access(dir.c_str(), W_OK) != 0) throw InputError(path, "", "cannot write (permission?): " + errno_text(errno));
}

void validate_output_paths(const std::vector<std::string>& paths) {
  for (std::size_t i = 0; i < paths.size(); ++i) {
    validate_output_path(paths[i]);
    for (std::size_t j = 0; j < i; ++j)
      if (same_place(resolve_output_path(paths[j]), resolve_output_path(paths[i])))
        throw InputError(paths[i], "", "is written twice by this command (also as " + paths[j] + ")");
  }
}

namespace {

// Keeps the contents of an existing target under a temporary name beside it (a hard link, or a
// copy where the file system has none). `backup` stays empty when there is no regular file to
// keep (no target, or one that turned into a directory since it was checked: its rename fails).
bool backup_existing(const std::string& target, std::string& backup, std::string& error) {
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return true;
  const std::string bak = temporary_name(target, "fdi-bak");
  if (::link(target.c_str(), bak.c_str()) == 0) {
    backup = bak;
    return true;
  }
  const int in = ::open(target.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) return error = errno_text(errno), false;
  const int out = ::open(bak.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, st.st_mode & 07777);
  if (out < 0) {
    error = errno_text(errno);
    ::close(in);
    return false;
  }
  std::array<char, 65536> buf{};
  bool ok = true;
  for (;;) {
    const ssize_t n = ::read(in, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = n == 0;
      break;
    }
    if (!write_all(out, std::string_view(buf.data(), static_cast<std::size_t>(n)))) {
      ok = false;
      break;
    }
  }
  if (!ok) error = errno_text(errno);
  ::close(in);
  if (::close(out) != 0 && ok) ok = false, error = errno_text(errno);
  if (!ok) {
    ::unlink(bak.c_str());
    return false;
  }
  backup = bak;
  return true;
}

}  // namespace

OutputSet::~OutputSet() { discard(); }

void OutputSet::add(const std::string& path, std::string_view text) {
  validate_output_path(path);
  Entry e;
  e.path = path;
  e.target = is_stdout(path) ? path : resolve_output_path(path);
  for (const auto& x : entries_)
    if (same_place(x.target, e.target)) throw InputError(path, "", "is written twice by this command (also as " + x.path + ")");
  if (is_stdout(path)) {
    e.text = std::string(text);
    entries_.push_back(std::move(e));
    return;
  }
  install_signal_handlers_once();
  // The target's permission bits are kept; a new file gets 0666 less the umask.
  struct stat st {};
  const bool existed = ::stat(e.target.c_str(), &st) == 0;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    const std::string tmp = temporary_name(e.target, "fdi-tmp");
    e.slot = claim_slot(tmp, path);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
      const int err = errno;
      release_slot(e.slot, false);
      e.slot = -1;
      if (err != EEXIST) throw InputError(path, "", "cannot write (permission?): " + errno_text(err));
    }
  }
  if (fd < 0) throw InputError(path, "", "cannot create a temporary file");
  bool ok = write_all(fd, text);
  int err = ok ? 0 : errno;
  if (ok && existed && ::fchmod(fd, st.st_mode & 07777) != 0) ok = false, err = errno;
  if (ok && ::fsync(fd) != 0) ok = false, err = errno;
  if (::close(fd) != 0 && ok) ok = false, err = errno;
  if (!ok) {
    release_slot(e.slot, true);
    throw InputError(path, "", "write failed (disk full?): " + errno_text(err));
  }
  entries_.push_back(std::move(e));
}

void OutputSet::commit() {
  struct Done {
    const Entry* e;
    std::string backup;  // a hard link to the old target, empty when there was none
  };
  std::vector<Done> done;
  std::string failure;
  const Entry* failed = nullptr;
  {
    const BlockSignals blocked;
    const bool several = entries_.size() > 1;
    // With several files, every existing target gets its backup BEFORE anything is renamed, so
    // that a failed rename can put all of them back; a target that cannot be backed up stops the
    // commit while every file is still untouched.
    std::vector<std::string> backups(entries_.size());
    if (several) {
      for (std::size_t i = 0; i < entries_.size() && !failed; ++i) {
        const Entry& e = entries_[i];
        if (is_stdout(e.path)) continue;
        std::string error;
        if (!backup_existing(e.target, backups[i], error)) failure = error, failed = &e;
      }
      if (failed) {
        for (const std::string& b : backups)
          if (!b.empty()) ::unlink(b.c_str());
        for (const Entry& e : entries_)
          if (!is_stdout(e.path)) release_slot(e.slot, true);
        const std::string path = failed->path;
        entries_.clear();
        throw InputError(path, "", "cannot keep a copy of the existing file to restore if a later output fails: " + failure);
      }
    }
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const Entry& e = entries_[i];
      if (is_stdout(e.path)) continue;
      Done d{&e, backups[i]};
      if (::rename(slot_path(e.slot), e.target.c_str()) != 0) {
        failure = errno_text(errno);
        failed = &e;
        for (std::size_t j = i; j < entries_.size(); ++j)
          if (!backups[j].empty()) ::unlink(backups[j].c_str());
        break;
      }
      done.push_back(std::move(d));
    }
    if (failed) {  // put back what was replaced, remove what was created
      for (const Done& d : done) {
        if (!d.backup.empty()) ::rename(d.backup.c_str(), d.e->target.c_str());
        else ::unlink(d.e->target.c_str());
      }
    } else {
      for (const Done& d : done)
        if (!d.backup.empty()) ::unlink(d.backup.c_str());
    }
    for (const Entry& e : entries_) {
      if (is_stdout(e.path)) continue;
      bool renamed = false;
      for (const Done& d : done) renamed = renamed || d.e == &e;
      release_slot(e.slot, failed != nullptr || !renamed);
    }
  }
  if (failed) {
    const std::string path = failed->path;
    entries_.clear();
    throw InputError(path, "", "cannot replace the file: " + failure);
  }
  for (const Done& d : done) sync_directory(directory_of(d.e->target));
  for (const Entry& e : entries_) {
    if (!is_stdout(e.path)) continue;
    errno = 0;
    bool written = false, flushed = true;
    int err = 0;
    if (document_fd() == STDOUT_FILENO) {
      written = std::fwrite(e.text.data(), 1, e.text.size(), stdout) == e.text.size();
      err = errno;
      flushed = std::fflush(stdout) == 0 && !std::ferror(stdout);
    } else {
      written = write_all(document_fd(), e.text);
      err = errno;
    }
    if (!written || !flushed) {
      const int code = flushed ? err : errno;
      std::clearerr(stdout);
      const std::string path = e.path;
      entries_.clear();
      throw InputError(path, "", "standard output: write failed: " + errno_text(code != 0 ? code : EIO));
    }
  }
  entries_.clear();
}

void set_standard_output_document(int fd) { document_fd() = fd; }

void OutputSet::discard() noexcept {
  for (const Entry& e : entries_) release_slot(e.slot, true);
  entries_.clear();
}

ScopedOutputSet::ScopedOutputSet(OutputSet& set) : previous_(active_set()) { active_set() = &set; }
ScopedOutputSet::~ScopedOutputSet() { active_set() = previous_; }

void write_text_atomic(const std::string& path, std::string_view text) {
  if (OutputSet* s = active_set()) {
    s->add(path, text);
    return;
  }
  OutputSet one;
  one.add(path, text);
  one.commit();
}

void commit_pending_outputs() {
  if (OutputSet* s = active_set()) s->commit();
}

}  // namespace fdi
