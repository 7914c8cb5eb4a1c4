#include "output/figures.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <stdexcept>

#include "files.hpp"
#include "system/process.hpp"

namespace dhgen {

namespace fs = std::filesystem;

namespace {

/// An open file descriptor, closed when it goes.
class Descriptor {
 public:
  explicit Descriptor(int fd = -1) : fd_(fd) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

[[noreturn]] void fail(const std::string& what, const fs::path& path, int error) {
  throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(error));
}

constexpr const char* kPrivatePrefix = ".dhgen-figures-";

/// Removes the private folders (PrivateFolder) that runs killed while gnuplot ran left in the
/// open folder `parent`: folders of this user's named after a process that is gone.
void remove_abandoned_folders(int parent, const fs::path& path) {
  std::error_code ec;
  for (const auto& file : fs::directory_iterator(path, ec)) {
    const std::string name = file.path().filename().string();
    struct stat st {};
    if (!left_by_dead_process(name, kPrivatePrefix) ||
        ::fstatat(parent, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISDIR(st.st_mode) ||
        st.st_uid != ::geteuid())
      continue;
    fs::remove_all(file.path(), ec);  // a symlink planted there meanwhile: only the link goes
  }
}

/// A folder of one gnuplot run: created in `parent` with mkdtemp (mode 0700, so only this
/// user can put a script or a symlink in it), used through descriptors (a folder renamed or
/// replaced in `parent` meanwhile is not followed), and removed with its files when it goes.
class PrivateFolder {
 public:
  explicit PrivateFolder(const fs::path& parent)
      : parent_(::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (parent_.get() < 0) fail("cannot draw figures in", parent, errno);
    remove_abandoned_folders(parent_.get(), parent);
    std::string path =
        (parent / (kPrivatePrefix + std::to_string(::getpid()) + "-XXXXXX")).string();
    if (::mkdtemp(path.data()) == nullptr) fail("cannot draw figures in", parent, errno);
    name_ = fs::path(path).filename().string();
    folder_ =
        ::openat(parent_.get(), name_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    struct stat st {};
    if (folder_ < 0 || ::fstat(folder_, &st) != 0 || st.st_uid != ::geteuid() ||
        (st.st_mode & 077) != 0) {
      remove();
      throw std::runtime_error("cannot draw figures in " + parent.string() + ": " + path +
                               " was replaced while it was being created");
    }
  }
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;
  ~PrivateFolder() { remove(); }

  int fd() const { return folder_; }
  int parent_fd() const { return parent_.get(); }

 private:
  /// Unlinks every file in the folder (gnuplot makes no folders), then the folder itself.
  void remove() noexcept {
    if (folder_ >= 0) {
      std::vector<std::string> names;
      const int listing = ::fcntl(folder_, F_DUPFD_CLOEXEC, 0);
      if (DIR* d = listing >= 0 ? ::fdopendir(listing) : nullptr) {
        while (const dirent* e = ::readdir(d))
          if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0)
            names.emplace_back(e->d_name);
        ::closedir(d);
      } else if (listing >= 0) {
        ::close(listing);
      }
      for (const std::string& n : names) ::unlinkat(folder_, n.c_str(), 0);
      ::close(folder_);
      folder_ = -1;
    }
    if (!name_.empty()) ::unlinkat(parent_.get(), name_.c_str(), AT_REMOVEDIR);
    name_.clear();
  }

  Descriptor parent_;
  std::string name_;
  int folder_ = -1;
};

/// All that is left to read from `fd`.
std::string read_all(int fd) {
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(std::strerror(errno));
    if (n == 0) return text;
    text.append(buffer, static_cast<std::size_t>(n));
  }
}

/// Copies the regular file `name` of the folder `from` (`dir`, for messages) into the folder
/// `to`. A symlink, a pipe or a folder of that name is an error, never followed or opened.
void copy_data(int from, int to, const std::string& name, const fs::path& dir) {
  const Descriptor in(::openat(from, name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  if (in.get() < 0) fail("cannot read", dir / name, errno);
  struct stat st {};
  if (::fstat(in.get(), &st) != 0) fail("cannot read", dir / name, errno);
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error("cannot read " + (dir / name).string() + ": not a regular file");
  std::string contents;
  try {
    contents = read_all(in.get());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot read " + (dir / name).string() + ": " + e.what());
  }
  create_file_at(to, name, contents);
}

bool plain_name(const std::string& name, bool dots) {
  return !name.empty() && name.front() != '.' &&
         name.find_first_not_of(dots ? "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789_-."
                                     : "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789_-") == std::string::npos;
}

std::string script_of(const std::vector<Figure>& figures) {
  std::string script = "set encoding utf8\n";
  for (const Figure& f : figures) {
    for (const char* terminal : {"svg", "png"}) {
      const bool svg = terminal == std::string("svg");
      script += "reset\n";
      script += svg ? fmt::format(
                          "set terminal svg size {},{} dynamic enhanced font 'Sans,13' background "
                          "rgb 'white'\n",
                          f.width, f.height)
                    : fmt::format("set terminal pngcairo size {},{} enhanced font 'Sans,11'\n",
                                  f.width, f.height);
      script += fmt::format("set output '{}.{}'\n", f.name, terminal);
      script += f.script;
      script += "\nunset output\n";
    }
  }
  return script;
}

}  // namespace

std::optional<fs::path> find_gnuplot() { return find_on_path("gnuplot"); }

std::string gnuplot_string(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'')
      out += "''";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

std::vector<std::string> render_figures(const std::vector<Figure>& figures, const fs::path& dir,
                                        double timeout_seconds) {
  std::set<std::string> data;
  for (const Figure& f : figures) {
    if (!plain_name(f.name, false))
      throw std::invalid_argument("figures: bad figure name '" + f.name + "'");
    for (const std::string& d : f.data) {
      if (!plain_name(d, true) || d == "figures.gp" || d == "gnuplot.log")
        throw std::invalid_argument("figures: bad data file name '" + d + "'");
      data.insert(d);
    }
  }
  if (figures.empty()) return {};
  // The script is written either way: with the data files beside it, it draws the figures
  // later where gnuplot is missing now.
  const std::string script = script_of(figures);
  write_file(dir / "figures.gp", script);
  const std::optional<fs::path> gnuplot = find_gnuplot();
  if (!gnuplot)
    return {
        "gnuplot is not installed: figures were not drawn. Their data files and script are in " +
        dir.string() +
        " (run `gnuplot figures.gp` there once gnuplot is installed: apt-get install gnuplot-nox)"};

  // gnuplot runs on copies in a folder only this user can write: the output folder may be
  // writable by others, who could swap the script or plant symlinks named like the figures.
  const PrivateFolder folder(dir);
  for (const std::string& d : data) copy_data(folder.parent_fd(), folder.fd(), d, dir);
  create_file_at(folder.fd(), "figures.gp", script);
  const Descriptor log(::openat(folder.fd(), "gnuplot.log",
                                O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600));
  if (log.get() < 0) fail("cannot draw figures in", dir, errno);
  ProcessOptions options;
  options.directory_fd = folder.fd();
  options.log_fd = log.get();
  options.timeout_seconds = timeout_seconds;
  const ProcessResult result = run_process({gnuplot->string(), "figures.gp"}, options);
  if (!result.ok()) {
    std::string said;
    if (::lseek(log.get(), 0, SEEK_SET) == 0) said = read_all(log.get());
    if (said.size() > 2000) said = "..." + said.substr(said.size() - 2000);
    return {"gnuplot failed (" + result.describe(options) + "), no figure was written: " + said};
  }
  for (const Figure& f : figures)
    for (const char* extension : {".svg", ".png"}) {
      const std::string name = f.name + extension;
      if (::renameat(folder.fd(), name.c_str(), folder.parent_fd(), name.c_str()) != 0)
        fail("cannot write", dir / name, errno);
    }
  return {};
}

}  // namespace dhgen
