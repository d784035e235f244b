#include "poincare/framework/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <vector>

#include "poincare/framework/error.h"

namespace poincare {

namespace {

namespace fs = std::filesystem;

// Where a file written to `path` ends up, and how.
struct Destination {
  std::string target;  // the file itself (a symbolic link's target)
  std::string folder;  // its folder, for the temporary file
  bool direct = false; // an existing non-regular file (a device, a pipe): written in place
  std::string error;   // why no file can be written there
};

Destination Resolve(const std::string& path) {
  Destination d;
  if (path.empty()) {
    d.error = "the path is empty";
    return d;
  }
  std::error_code ec;
  fs::path target(path);
  // /dev/stdout and /proc/self/fd/N are links to whatever the descriptor is open on (a
  // redirected output file): written in place, never replaced.
  if ((path.rfind("/dev/", 0) == 0 || path.rfind("/proc/", 0) == 0) && fs::exists(target, ec)) {
    d.target = path;
    d.direct = !fs::is_directory(target, ec);
    if (!d.direct) d.error = "it is a folder";
    return d;
  }
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    const fs::path canonical = fs::weakly_canonical(target, ec);
    if (!ec) target = canonical;
  }
  d.target = target.string();
  const fs::file_status status = fs::status(target, ec);
  if (fs::is_directory(status)) {
    d.error = "it is a folder";
    return d;
  }
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    d.direct = true;
    return d;
  }
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  d.folder = folder.string();
  const fs::file_status folder_status = fs::status(folder, ec);
  if (!fs::exists(folder_status)) {
    d.error = "the folder '" + d.folder + "' does not exist";
  } else if (!fs::is_directory(folder_status)) {
    d.error = "'" + d.folder + "' is not a folder";
  } else if (fs::exists(status) && ::access(d.target.c_str(), W_OK) != 0) {
    d.error = "the file is not writable (" + std::string(std::strerror(errno)) + ")";
  }
  return d;
}

// Creates a new empty file with a unique name in `folder` beside `target`'s name; returns
// its name, or an empty string with errno set.
std::string MakeTemporary(const std::string& folder, const std::string& target) {
  const std::string name = fs::path(target).filename().string();
  std::string pattern = (fs::path(folder) / ("." + name + ".tmp-XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const int fd = ::mkstemp(buffer.data());
  if (fd < 0) return "";
  // mkstemp makes the file 0600; give it what a new file would get (0666 less the umask).
  const mode_t mask = ::umask(022);
  ::umask(mask);
  (void)::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  return std::string(buffer.data());
}

// The descriptor that /dev/stdout, /dev/stderr, /dev/fd/N or /proc/self/fd/N names, or -1.
int OwnDescriptor(const std::string& path) {
  if (path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    const std::string p(prefix);
    if (path.rfind(p, 0) != 0 || path.size() == p.size() || path.size() > p.size() + 6) continue;
    const std::string digits = path.substr(p.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
    return std::stoi(digits);
  }
  return -1;
}

std::string ErrnoText(int error) {
  return error != 0 ? std::string(std::strerror(error)) : std::string("an I/O error");
}

}  // namespace

// A stream buffer writing to a file descriptor with write(2), which keeps the errno of the
// first failed write (an ofstream only says that something failed).
class OutputFile::Buffer : public std::streambuf {
 public:
  explicit Buffer(int fd) : fd_(fd), data_(1 << 16) { setp(data_.data(), data_.data() + data_.size()); }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!Drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return Drain() ? 0 : -1; }

 private:
  bool Drain() {
    const char* p = pbase();
    while (error_ == 0 && p < pptr()) {
      const ssize_t n = ::write(fd_, p, static_cast<size_t>(pptr() - p));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error_ = n < 0 ? errno : EIO;
        break;
      }
      p += n;
    }
    setp(data_.data(), data_.data() + data_.size());
    return error_ == 0;
  }

  int fd_;
  int error_ = 0;
  std::vector<char> data_;
};

OutputFile::OutputFile(std::string path, std::string function)
    : path_(std::move(path)), function_(std::move(function)), stream_(nullptr) {
  const Destination d = Resolve(path_);
  POINCARE_THROW_UNLESS(d.error.empty(), function_, ": cannot write '", path_, "': ", d.error,
                        ".");
  target_ = d.target;
  if (!d.direct) {
    errno = 0;
    temporary_ = MakeTemporary(d.folder, d.target);
    POINCARE_THROW_UNLESS(!temporary_.empty(), function_, ": cannot write '", path_,
                          "': no file can be created in the folder '", d.folder, "' (",
                          ErrnoText(errno), ").");
  }
  errno = 0;
  // The process's own streams are written through their descriptor (a copy of it), so that
  // the text shares its position with what else goes there; another device or a pipe is
  // appended to, never truncated.
  const int own = OwnDescriptor(path_);
  if (own >= 0) {
    fd_ = ::fcntl(own, F_DUPFD_CLOEXEC, 3);
  } else {
    fd_ = d.direct ? ::open(target_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC)
                   : ::open(temporary_.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  }
  if (fd_ < 0) Fail("cannot open it (" + ErrnoText(errno) + ")");
  buffer_ = std::make_unique<Buffer>(fd_);
  stream_.rdbuf(buffer_.get());
  stream_ << std::setprecision(17);
}

OutputFile::~OutputFile() {
  if (committed_) return;
  Close();
  if (!temporary_.empty()) std::remove(temporary_.c_str());
}

void OutputFile::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void OutputFile::Fail(const std::string& what) {
  Close();
  const bool replaced = !temporary_.empty();
  if (replaced) std::remove(temporary_.c_str());
  temporary_.clear();
  internal::ThrowLogicError(internal::StrCat(
      function_, ": writing '", path_, "' failed: ", what,
      replaced ? "; the file was left as it was." : "."));
}

void OutputFile::Commit() {
  POINCARE_THROW_UNLESS(!committed_, function_, ": '", path_, "' was committed already.");
  stream_.flush();
  if (buffer_->error() != 0) Fail(ErrnoText(buffer_->error()));
  if (!stream_) Fail("a write failed");
  errno = 0;
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) Fail(ErrnoText(errno));
  if (!temporary_.empty() && std::rename(temporary_.c_str(), target_.c_str()) != 0)
    Fail("cannot rename the temporary file '" + temporary_ + "' to it (" + ErrnoText(errno) + ")");
  committed_ = true;
}

std::string CheckOutputPath(const std::string& path) {
  const Destination d = Resolve(path);
  if (!d.error.empty()) return "cannot write '" + path + "': " + d.error;
  if (d.direct) {
    const int fd = ::open(d.target.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd < 0) return "cannot write '" + path + "': " + ErrnoText(errno);
    ::close(fd);
    return "";
  }
  errno = 0;
  const std::string probe = MakeTemporary(d.folder, d.target);
  if (probe.empty())
    return "cannot write '" + path + "': no file can be created in the folder '" + d.folder +
           "' (" + ErrnoText(errno) + ")";
  std::remove(probe.c_str());
  return "";
}

void WriteTextFile(const std::string& path, const std::string& text, const std::string& function) {
  OutputFile file(path, function);
  file.stream() << text;
  file.Commit();
}

}  // namespace poincare
