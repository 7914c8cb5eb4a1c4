#include "files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <set>
#include <stdexcept>

namespace dhgen {

namespace fs = std::filesystem;

namespace {

/// Writes all of `contents` to `fd`; 0, or the errno of the failure.
int write_all(int fd, const std::string& contents) {
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  return 0;
}

/// Creates a new file beside `target` and writes `contents`; returns its path.
fs::path write_temporary(const fs::path& target, const std::string& contents) {
  static thread_local std::mt19937_64 random{std::random_device{}()};
  for (int attempt = 0; attempt < 16; ++attempt) {
    const fs::path tmp = target.string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                         std::to_string(random() % 1000000000);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno == EEXIST) continue;
    if (fd < 0)
      throw std::runtime_error("cannot write " + target.string() + ": " + std::strerror(errno));
    if (const int error = write_all(fd, contents); error != 0) {
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write " + target.string() + ": " + std::strerror(error));
    }
    if (::close(fd) != 0) {
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write " + target.string() + ": " + std::strerror(errno));
    }
    return tmp;
  }
  throw std::runtime_error("cannot write " + target.string() + ": no free temporary name");
}

}  // namespace

bool left_by_dead_process(const std::string& name, const std::string& prefix) {
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  const std::size_t digits = name.find_first_not_of("0123456789", prefix.size());
  if (digits == prefix.size() || digits == std::string::npos || name[digits] != '-' ||
      digits - prefix.size() > 9)
    return false;
  const long pid = std::stol(name.substr(prefix.size(), digits - prefix.size()));
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

void remove_abandoned_temporaries(const fs::path& folder) {
  const int dir = ::open(folder.empty() ? "." : folder.c_str(),
                         O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (dir < 0) return;
  std::error_code ec;
  for (const auto& file : fs::directory_iterator(folder.empty() ? "." : folder, ec)) {
    const std::string name = file.path().filename().string();
    const std::size_t tmp = name.rfind(".tmp-");
    if (tmp == std::string::npos || tmp == 0 ||
        name.find_first_not_of("0123456789-", tmp + 5) != std::string::npos ||
        !left_by_dead_process(name.substr(tmp), ".tmp-"))
      continue;
    struct stat st;
    if (::fstatat(dir, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode) &&
        st.st_uid == ::geteuid())
      ::unlinkat(dir, name.c_str(), 0);
  }
  ::close(dir);
}

void write_files(const FileSet& files) {
  std::set<fs::path> folders;
  for (const auto& [path, contents] : files) {
    std::error_code ec;
    if (!path.parent_path().empty()) fs::create_directories(path.parent_path(), ec);
    if (folders.insert(path.parent_path()).second) remove_abandoned_temporaries(path.parent_path());
    const fs::file_status status = fs::symlink_status(path, ec);
    if (fs::exists(status) && !fs::is_regular_file(status))
      throw std::runtime_error("cannot write " + path.string() +
                               ": it exists and is not a regular file");
  }
  std::vector<fs::path> temporaries;
  const auto discard = [&] {
    for (const fs::path& tmp : temporaries) ::unlink(tmp.c_str());
  };
  try {
    for (const auto& [path, contents] : files)
      temporaries.push_back(write_temporary(path, contents));
  } catch (...) {
    discard();
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(temporaries[i].c_str(), files[i].first.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      discard();
      throw std::runtime_error("cannot write " + files[i].first.string() + ": " + why);
    }
  }
}

void write_file(const fs::path& path, const std::string& contents) {
  write_files({{path, contents}});
}

void create_file_at(int folder, const std::string& name, const std::string& contents) {
  const int fd =
      ::openat(folder, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot write " + name + ": " + std::strerror(errno));
  const int error = write_all(fd, contents);
  if (::close(fd) != 0 || error != 0) {
    const std::string why = std::strerror(error != 0 ? error : errno);
    ::unlinkat(folder, name.c_str(), 0);
    throw std::runtime_error("cannot write " + name + ": " + why);
  }
}

}  // namespace dhgen
