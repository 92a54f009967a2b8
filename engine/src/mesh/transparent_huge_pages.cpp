#include "acsmesh/transparent_huge_pages.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#if defined(__GLIBC__)
#include <unistd.h>
#endif

namespace acsmesh {

std::optional<std::string> tunables_for_huge_pages(const char* tunables, const char* opt_out,
                                                   std::string_view thp_mode) {
  if (opt_out != nullptr && std::strcmp(opt_out, "0") == 0) return std::nullopt;
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.hugetlb=") != nullptr) {
    return std::nullopt;
  }
  // "always" gives huge pages unasked and "never" not at all; the selected mode is bracketed.
  if (thp_mode.find("[madvise]") == std::string_view::npos) return std::nullopt;
  std::string out = tunables != nullptr && *tunables != '\0' ? std::string(tunables) + ":" : "";
  return out + "glibc.malloc.hugetlb=1";
}

void restart_with_transparent_huge_pages(char** argv) {
#if defined(__GLIBC__)
  std::ifstream mode_file("/sys/kernel/mm/transparent_hugepage/enabled");
  const std::string mode((std::istreambuf_iterator<char>(mode_file)),
                         std::istreambuf_iterator<char>());
  const char* before = std::getenv("GLIBC_TUNABLES");
  const std::optional<std::string> tunables =
      tunables_for_huge_pages(before, std::getenv("ACSMESH_HUGE_PAGES"), mode);
  if (!tunables) return;
  const std::optional<std::string> saved =
      before != nullptr ? std::optional<std::string>(before) : std::nullopt;
  if (setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: the exec failed (no /proc, say). Run on as we are.
  if (saved) {
    setenv("GLIBC_TUNABLES", saved->c_str(), 1);
  } else {
    unsetenv("GLIBC_TUNABLES");
  }
#else
  (void)argv;
#endif
}

bool malloc_asks_for_huge_pages() {
#if defined(__GLIBC__)
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  return tunables != nullptr && std::strstr(tunables, "glibc.malloc.hugetlb=1") != nullptr;
#else
  return false;
#endif
}

}  // namespace acsmesh
