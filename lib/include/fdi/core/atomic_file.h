// The one writer of output files: whole or not at all, and never over an input or a special file.
//
// write_text_atomic() writes to a temporary file in the target's directory, named
// `.NAME.fdi-tmp.PID.XXXXXX` (a leftover is recognisable as fdi's), flushes it to the disk (fsync),
// checks close(), then renames it over the target, so a reader never sees a partial file and a
// failed write leaves the old file (or no file) behind. Every failure is bad input or an
// unwritable output, and so an fdi::InputError naming the path (the command-line tools exit with
// status 2, README and docs/CONTRACTS.md section 2): a missing directory, no permission, a full
// disk, a failed rename.
//
// The output rules (docs/CONTRACTS.md section 2, "Output files"):
// - `-` is standard output.
// - A symbolic link is written through: the file replaced is the link's final target (the link
//   stays a link; a dangling link creates its target). The target's permission bits are kept.
// - A target that exists and is not a regular file (a directory, FIFO, device node, socket) is
//   refused: `-o /dev/null` does not replace the device node.
// - A target that is the same file (st_dev, st_ino) as an input of the command (register_input)
//   is refused, whatever the path that names it (another spelling, a hard link, a symlink).
// - Temporary files are removed when the process gets SIGINT, SIGTERM or SIGHUP: a handler (installed
//   at the first temporary file, only where the signal's disposition is the default) unlinks the
//   registered temporary paths (async-signal-safe: unlink on fixed buffers) and re-raises.
// - An OutputSet commits several outputs together: all temporary files are written first, then
//   renamed with the signals blocked; a failed rename restores the files already replaced (from
//   hard-link backups), so either every output is the new one or every one is the old one.
//   While a ScopedOutputSet is active, write_text_atomic() adds to it instead of committing: the
//   fdi command runs each command inside one, so every command's outputs commit together, after
//   the command succeeded.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace fdi {

// At most this many outputs are pending at once (temporary files the signal handler knows).
inline constexpr std::size_t kMaxPendingOutputs = 32;

// Registers a file the running command reads (follows symbolic links; a path that does not name
// an existing file is ignored). Outputs resolving to it are refused from then on.
void register_input(const std::string& path);
void clear_inputs();

// The file written for `path`: symbolic links followed to their final target (at most 40).
// InputError on a link loop.
std::string resolve_output_path(const std::string& path);

// Checks now, without touching any file, what writing `path` would refuse: a missing or
// unwritable directory, a non-regular target, a target that is an input. InputError(path, "", why).
void validate_output_path(const std::string& path);
// Each path as above, and no two naming the same file.
void validate_output_paths(const std::vector<std::string>& paths);

// Several outputs committed together (see above). Not thread-safe; one set per command.
class OutputSet {
 public:
  OutputSet() = default;
  ~OutputSet();  // discards what was not committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Validates `path`, writes `text` to its temporary file (fsync, close checked). InputError on
  // any failure (the temporary removed) or when `path` is already in the set.
  void add(const std::string& path, std::string_view text);
  // Renames every temporary over its target (standard output written last): all or nothing.
  // A failed write or flush of standard output (a full disk, a closed pipe) throws InputError
  // naming "-": "-: standard output: write failed: <strerror>" (the files are already replaced).
  void commit();
  // Removes the temporary files.
  void discard() noexcept;
  bool empty() const noexcept { return entries_.empty(); }

 private:
  struct Entry {
    std::string path;    // as given (messages)
    std::string target;  // resolved through symlinks
    std::string text;    // for "-" (standard output) only
    int slot = -1;       // temporary path registered for the signal handler; -1 for "-"
  };
  std::vector<Entry> entries_;
};

// Makes `set` the one write_text_atomic() adds to, for the scope's lifetime.
class ScopedOutputSet {
 public:
  explicit ScopedOutputSet(OutputSet& set);
  ~ScopedOutputSet();
  ScopedOutputSet(const ScopedOutputSet&) = delete;
  ScopedOutputSet& operator=(const ScopedOutputSet&) = delete;

 private:
  OutputSet* previous_;
};

// Writes `text` to `path`: added to the active OutputSet if there is one, else committed now.
void write_text_atomic(const std::string& path, std::string_view text);

// Where a document written to "-" goes: file descriptor 1 (standard output) unless a program moves
// its own messages off standard output and keeps the document's descriptor apart (the fdi tool,
// when a command writes a document to "-", sends its summaries to standard error).
void set_standard_output_document(int fd);

// Commits the active OutputSet now (a command that hands a written file to another program,
// fdi plot --png); nothing without one.
void commit_pending_outputs();

}  // namespace fdi
