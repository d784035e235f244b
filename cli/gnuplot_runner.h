#pragma once
// Runs gnuplot for the examples and the command-line tool without ever handing a user's
// text to a shell or to gnuplot as code:
//  - gnuplot is started with posix_spawnp() and an argv (no shell), its script in a
//    temporary file of our own, its output and errors in another (both from mkstemp, removed
//    on every exit path);
//  - every file name or title in a script goes through GnuplotQuote(), gnuplot's
//    single-quoted string syntax, in which nothing is special but the quote itself (written
//    twice); text with a line break or another control character is refused (it would end
//    the script's line);
//  - the plot is drawn into a temporary file beside the output (mkstemps) and renamed to
//    the output only when gnuplot succeeded and the file is complete (gnuplot does not
//    report failed writes), so a failed plot leaves no partial file;
//  - the terminal is chosen from the output's extension (.png, .svg, .pdf) or refused.

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "poincare/cli/exit_status.h"

extern char** environ;

namespace poincare::cli {

/// `text` as a gnuplot single-quoted string literal. @throws UsageError (exit_status.h) if
/// it contains a control character (a line break would end the script's line): a name from
/// the command line that cannot be plotted.
inline std::string GnuplotQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw UsageError("'" + text.substr(0, 80) +
                       "' contains a control character (a line break?), which a gnuplot "
                       "script cannot hold");
    out += c == '\'' ? std::string("''") : std::string(1, c);
  }
  return out + "'";
}

/// The output formats a plot can be written in, by extension.
inline const char* GnuplotFormats() { return ".png, .svg or .pdf"; }

/// The `set terminal` line for `output`'s extension (case-insensitive), or an empty string
/// for an extension that is not one of GnuplotFormats(). Sizes in pixels (pdf: at 100 dpi).
inline std::string GnuplotTerminal(const std::string& output, int width = 900, int height = 600) {
  std::string ext = std::filesystem::path(output).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  if (ext == ".png") return "set terminal pngcairo size " + size + "\n";
  if (ext == ".svg") return "set terminal svg size " + size + " background rgb 'white'\n";
  if (ext == ".pdf")
    return "set terminal pdfcairo size " + std::to_string(width / 100.0) + "in," +
           std::to_string(height / 100.0) + "in\n";
  return "";
}

/// True if an executable `gnuplot` is on PATH.
inline bool HaveGnuplot() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  size_t begin = 0;
  while (begin <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::string dir = dirs.substr(begin, end - begin);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return true;
    begin = end + 1;
  }
  return false;
}

/// A file with a unique name made by mkstemps() in `folder` (name `.poincare-XXXXXX` plus
/// `suffix`), removed when this goes out of scope unless Release() was called.
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& folder, const std::string& suffix = "") {
    const std::string dir = folder.empty() ? "." : folder;
    std::string pattern = dir + "/.poincare-XXXXXX" + suffix;
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    const int fd = ::mkstemps(buffer.data(), static_cast<int>(suffix.size()));
    if (fd < 0)
      throw std::runtime_error("cannot create a temporary file in '" + dir + "': " +
                               std::strerror(errno));
    // mkstemps makes it 0600; a plot renamed into place gets 0666 less the umask.
    const mode_t mask = ::umask(022);
    ::umask(mask);
    (void)::fchmod(fd, 0666 & ~mask);
    ::close(fd);
    path_ = buffer.data();
  }
  ~TemporaryFile() {
    if (!path_.empty()) std::remove(path_.c_str());
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const std::string& path() const { return path_; }
  /// Keeps the file (it was renamed away).
  void Release() { path_.clear(); }

 private:
  std::string path_;
};

/// The folder of the temporary files: $TMPDIR or /tmp.
inline std::string TemporaryFolder() { return std::filesystem::temp_directory_path().string(); }

/// Runs gnuplot on `script` (no shell). Returns an empty string on success, else one line:
/// why it failed, with gnuplot's last message line.
inline std::string RunGnuplotScript(const std::string& script) {
  if (!HaveGnuplot()) return "gnuplot is not installed (Debian: apt-get install gnuplot-nox)";
  TemporaryFile script_file(TemporaryFolder(), ".gp");
  TemporaryFile log_file(TemporaryFolder(), ".log");
  {
    std::ofstream file(script_file.path());
    file << script;
    file.flush();
    if (!file) return "cannot write the gnuplot script '" + script_file.path() + "'";
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log_file.path().c_str(), O_WRONLY | O_TRUNC, 0);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string program = "gnuplot", script_path = script_file.path();
  char* argv[] = {program.data(), script_path.data(), nullptr};
  pid_t pid = -1;
  const int spawned = ::posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return std::string("cannot start gnuplot: ") + std::strerror(spawned);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string last;
  {
    std::ifstream log(log_file.path());
    for (std::string line; std::getline(log, line);)
      if (line.find_first_not_of(" \t^") != std::string::npos) last = line;
  }
  const bool failed = !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  if (!failed) return "";
  return "gnuplot failed" + (last.empty() ? std::string() : ": " + last);
}

/// An empty string if the file at `path` ends as a complete file of its format (.png: the
/// IEND chunk; .svg: the closing </svg>; .pdf: %%EOF), else why not. gnuplot's cairo
/// terminals exit with success even when their writes failed (a full disk, a file-size
/// limit), so the file itself is checked.
inline std::string CheckPlotFileIsComplete(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "gnuplot wrote nothing";
  const std::streamoff size = in.tellg();
  const std::streamoff tail_size = std::min<std::streamoff>(size, 1024);
  std::string tail(static_cast<size_t>(tail_size), '\0');
  in.seekg(size - tail_size);
  in.read(tail.data(), tail_size);
  if (!in || size == 0) return "gnuplot wrote nothing";
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  bool complete = true;
  if (ext == ".png") {
    static const char kEnd[] = "IEND\xae\x42\x60\x82";
    complete = tail.size() >= 8 && tail.compare(tail.size() - 8, 8, kEnd, 8) == 0;
  } else if (ext == ".svg") {
    complete = tail.find("</svg>") != std::string::npos;
  } else if (ext == ".pdf") {
    complete = tail.find("%%EOF") != std::string::npos;
  }
  if (complete) return "";
  return "gnuplot's output is incomplete (" + std::to_string(size) +
         " bytes; a full disk or a file-size limit?)";
}

/// Draws `commands` (a gnuplot script without `set terminal` and `set output`) into
/// `output`, whose extension chooses the terminal. The plot is made in a temporary file
/// beside `output` and renamed to it on success. Returns an empty string on success, else
/// one line saying why not.
inline std::string PlotWithGnuplot(const std::string& output, const std::string& commands,
                                   int width = 900, int height = 600) {
  const std::string terminal = GnuplotTerminal(output, width, height);
  if (terminal.empty())
    return std::string("the format is chosen from the extension: ") + GnuplotFormats();
  try {
    const std::filesystem::path out(output);
    const std::string folder = out.has_parent_path() ? out.parent_path().string() : ".";
    TemporaryFile drawing(folder, out.extension().string());
    const std::string why = RunGnuplotScript(terminal + "set output " +
                                             GnuplotQuote(drawing.path()) + "\n" + commands +
                                             "\nunset output\n");
    if (!why.empty()) return why;
    const std::string incomplete = CheckPlotFileIsComplete(drawing.path());
    if (!incomplete.empty()) return incomplete;
    if (std::rename(drawing.path().c_str(), output.c_str()) != 0)
      return std::string("cannot rename the plot to it: ") + std::strerror(errno);
    drawing.Release();
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace poincare::cli
