#pragma once
// Files written so that nothing already written is lost: every write is checked after it is
// flushed to disk (a full disk shows up at write, fsync or close), a file is replaced only by
// renaming a complete temporary copy over it, and a failed append is cut back to where it started.

#include <functional>
#include <string>
#include <string_view>

namespace saferl {

// the whole file; throws std::runtime_error naming it (and saying when it is a directory)
std::string read_file(const std::string& path);

// replaces `path` by `bytes`: a temporary file of its own name (path.tmp-PID) in the same
// directory, written, fsync'd and closed (each checked), renamed over `path`, and the directory
// fsync'd. On any failure the temporary is removed, `path` is as it was, and std::runtime_error
// names the file and the system's reason.
void write_file_atomically(const std::string& path, std::string_view bytes);

// puts `finished`, a complete file beside `path` (a tool's output), in the place of `path` in one
// rename, and fsyncs the directory. On failure `finished` is removed, `path` is as it was, and
// std::runtime_error names `path` and the reason.
void publish_file(const std::string& finished, const std::string& path);

// A file written in pieces (a rollout's rows) and published whole: until commit() the bytes go to
// path.partial-PID beside `path`, in blocks, each write checked; commit() writes the rest, fsyncs,
// closes and publishes it (publish_file). Destroyed without a commit (an exception, a failed
// write), the partial file is removed and `path` is as it was. Throws as write_file_atomically.
class FileWriter {
 public:
  explicit FileWriter(std::string path);
  ~FileWriter();
  void write(std::string_view bytes);
  void commit();
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;

 private:
  void flush();
  std::string path_, partial_, buffer_;
  int fd_ = -1;
};

// appends `bytes` to `path` in one go (written, fsync'd, closed, each checked); on a failure the
// file is cut back to its previous length, so no partial row stays, and std::runtime_error names it
void append_to_file(const std::string& path, std::string_view bytes);

namespace testing {
// Fault injection for tests: called before each write, fsync, rename and append above with the
// file's path and the operation ("write", "fsync", "rename", "append"); a nonzero return makes
// that operation fail with that errno. An empty function (the default) injects nothing.
void set_file_fault(std::function<int(const std::string& path, const char* operation)> fault);
}  // namespace testing

}  // namespace saferl
