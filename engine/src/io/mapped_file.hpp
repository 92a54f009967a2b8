#pragma once
// A read-only view of a whole file through mmap with MAP_POPULATE: the kernel maps the page
// cache in one go instead of copying into a zero-filled buffer page by page (the copy and its
// page faults were most of the time of reading a 21 MB PLY).

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <string_view>

namespace acsmesh::io {

class MappedFile {
 public:
  MappedFile() = default;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile() {
    if (data_ != nullptr && data_ != MAP_FAILED) munmap(data_, size_);
  }

  // Maps `size` bytes of the file; returns 0 on success, else an errno value.
  int open(const char* path, std::size_t size) {
    const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return errno;
    size_ = size;
    data_ = size == 0 ? nullptr : mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    const int err = data_ == MAP_FAILED ? errno : 0;
    ::close(fd);
    return err;
  }

  std::string_view bytes() const {
    return data_ == nullptr || data_ == MAP_FAILED
               ? std::string_view()
               : std::string_view(static_cast<const char*>(data_), size_);
  }

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace acsmesh::io
