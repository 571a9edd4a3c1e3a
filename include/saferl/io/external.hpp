#pragma once
// The programs saferl hands work to (gnuplot draws the figures, ffmpeg encodes the videos), run
// so that no user string becomes syntax: each is started by its argument vector, never through a
// shell; a string that goes into a gnuplot script goes in as an escaped literal; and what a
// program wrote is checked for its format's end before it replaces anything (a full disk makes
// gnuplot and ffmpeg exit 0 over a truncated file).

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace saferl {

// the program's path on PATH (as execvp would find it), or empty
std::string find_program(const std::string& name);

// Runs argv[0] (looked up on PATH) with its arguments, stdin from /dev/null, stdout and stderr
// appended to `output_path` (empty: inherited); waits for it and returns its exit status (128 + the
// signal's number when a signal ended it). Throws std::runtime_error naming the program when it
// cannot be started.
int run_program(const std::vector<std::string>& argv, const std::string& output_path);

// A program that reads what is written to it on its stdin (ffmpeg taking raw frames); its stdout
// and stderr are this process's. SIGPIPE is ignored while writing, so a program that stopped
// early is an error here.
class ProgramPipe {
 public:
  explicit ProgramPipe(const std::vector<std::string>& argv);
  ~ProgramPipe();  // without close(): the pipe is closed and the program waited for
  ProgramPipe(const ProgramPipe&) = delete;
  ProgramPipe& operator=(const ProgramPipe&) = delete;
  // false when the program no longer reads (it exited)
  bool write(const void* data, std::size_t size);
  // closes its stdin and waits: its exit status, as run_program's
  int close();

 private:
  int fd_ = -1;
  pid_t pid_ = -1;
};

// s as a gnuplot string literal that is only ever that string: double-quoted, and every byte but
// letters, digits, space and . , _ - + / : = ( ) % written as an octal escape, so that no quote,
// newline, backquote (command substitution), @ (macro) or backslash in a run's name or a title
// can end the literal or reach gnuplot's parser
std::string gnuplot_string(const std::string& s);

// The formats whose end is checked, by the file name's extension (any case): .png (its IEND chunk
// last), .svg (its closing </svg> last), .gif (its trailer byte, after a header), .mp4 (a chain of
// boxes that ends exactly at the file's end, with its moov and mdat boxes).
// Throws std::runtime_error saying what `writer` left in `path` when the file is missing, empty,
// or cut short, and std::invalid_argument for another extension.
void check_complete_file(const std::string& path, const std::string& writer);

}  // namespace saferl
