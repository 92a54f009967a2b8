#include "durable_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>

namespace acsmesh::server {

namespace {

[[noreturn]] void throw_errno(const char* what, const std::filesystem::path& path) {
  throw std::system_error(errno, std::generic_category(), std::string(what) + " " + path.string());
}

// Closes the descriptor on every path out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

void write_synced_prefix(const std::filesystem::path& path, std::string_view bytes,
                         std::size_t prefix) {
  Fd f{::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
  if (f.fd < 0) throw_errno("cannot create", path);
  const char* p = bytes.data();
  std::size_t left = std::min(prefix, bytes.size());
  while (left > 0) {
    const ssize_t n = ::write(f.fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_errno("cannot write", path);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(f.fd) != 0) throw_errno("cannot fsync", path);
  const int fd = f.fd;
  f.fd = -1;
  if (::close(fd) != 0) throw_errno("cannot close", path);
}

void write_synced(const std::filesystem::path& path, std::string_view bytes) {
  write_synced_prefix(path, bytes, bytes.size());
}

void rename_file(const std::filesystem::path& from, const std::filesystem::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) throw_errno("cannot rename to", to);
}

void sync_directory(const std::filesystem::path& dir) {
  Fd f{::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (f.fd < 0) throw_errno("cannot open directory", dir);
  if (::fsync(f.fd) != 0) throw_errno("cannot fsync directory", dir);
}

std::string read_whole_file(const std::filesystem::path& path, std::size_t max_bytes) {
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) throw_errno("cannot open", path);
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw_errno("cannot stat", path);
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    throw std::length_error(path.string() + " has " + std::to_string(st.st_size) +
                            " bytes, more than the " + std::to_string(max_bytes) + " allowed");
  }
  std::string out(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::read(f.fd, out.data() + done, out.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_errno("cannot read", path);
    }
    if (n == 0) break;  // shrank while reading
    done += static_cast<std::size_t>(n);
  }
  out.resize(done);
  return out;
}

}  // namespace acsmesh::server
