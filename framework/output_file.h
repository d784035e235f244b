#pragma once
/// @file
/// OutputFile: writes a file so that a failed write (a full disk, a folder that is not
/// writable, a file-size limit) never leaves a truncated file under the file's name. Every
/// writer of poincare (the logs' and the sweeps' CSV, the tool's outputs) writes through it.
///
/// The text goes to a new temporary file in the same folder (mkstemp, so its name is unique
/// and nobody else's file is touched), which replaces `path` with one rename() only when it
/// has been completely written, flushed and closed without an error. If anything fails, the
/// temporary file is removed and `path` keeps its previous content (or stays absent).
///
/// A `path` that exists and is not a regular file (a character device such as /dev/full, a
/// named pipe), or that exists under /dev or /proc (/dev/stdout is a link to whatever the
/// output is redirected to), is written directly instead, since it must not be replaced;
/// its stream is checked all the same. A symbolic link is followed: its target is replaced,
/// not the link. The new file gets the usual permissions (0666 less the umask).
///
///   OutputFile file(path, "SignalLog::WriteCsv()");
///   file.stream() << "time_sec,x\n";
///   file.Commit();  // throws if any write failed; only now does `path` change

#include <memory>
#include <ostream>
#include <string>

namespace poincare {

class OutputFile {
 public:
  /// Creates the temporary file beside `path` (or opens `path` directly, see above).
  /// `function` names the writer in messages ("SignalLog::WriteCsv()").
  /// @throws std::exception if `path` is empty or a folder, its folder does not exist, or
  ///         no file can be created there; the message names `path` and the reason.
  OutputFile(std::string path, std::string function);
  /// Removes the temporary file unless Commit() succeeded.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// The stream to write to (precision 17).
  std::ostream& stream() { return stream_; }
  /// Flushes and closes the file, checks that every write succeeded, and renames the
  /// temporary file to `path`. @throws std::exception naming `path` if a write, the close or
  /// the rename failed (the temporary file is removed; `path` is unchanged).
  void Commit();

  const std::string& path() const { return path_; }

 private:
  class Buffer;  // a stream buffer on the file descriptor that keeps the first write error
  [[noreturn]] void Fail(const std::string& what);
  void Close();

  std::string path_;       // as given, for messages
  std::string target_;     // where the file ends up (a symbolic link's target)
  std::string temporary_;  // empty when writing directly
  std::string function_;
  int fd_ = -1;
  std::unique_ptr<Buffer> buffer_;
  std::ostream stream_;
  bool committed_ = false;
};

/// Checks, before a long computation, that a file can be written at `path`, by the same
/// rules as OutputFile (it creates and removes a temporary file in the folder). Returns an
/// empty string if it can, else why not, in one line ("the folder '/x' does not exist").
std::string CheckOutputPath(const std::string& path);

/// Writes `text` to `path` through an OutputFile. @throws std::exception as Commit() does.
void WriteTextFile(const std::string& path, const std::string& text, const std::string& function);

}  // namespace poincare
