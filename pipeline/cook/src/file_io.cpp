#include "meadow/cook/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>

namespace meadow::cook {

namespace {

template <class Buffer>
bool read_into(const std::filesystem::path& path, Buffer& out, std::string& error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    error = S_ISDIR(st.st_mode) ? "is a folder" : std::strerror(errno);
    ::close(fd);
    return false;
  }
  out.resize(size_t(st.st_size));
  size_t done = 0;
  // The size is a hint: a file that grows while it is read is read to its end.
  char more[4096];
  for (;;) {
    const bool into_out = done < out.size();
    const ssize_t n = into_out ? ::read(fd, reinterpret_cast<char*>(out.data()) + done, out.size() - done)
                               : ::read(fd, more, sizeof more);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    if (!into_out) out.insert(out.end(), more, more + n);
    done += size_t(n);
  }
  out.resize(done);
  ::close(fd);
  return true;
}

}  // namespace

bool read_file(const std::filesystem::path& path, std::vector<uint8_t>& out, std::string& error) {
  return read_into(path, out, error);
}

bool read_file(const std::filesystem::path& path, std::string& out, std::string& error) {
  return read_into(path, out, error);
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace meadow::cook
