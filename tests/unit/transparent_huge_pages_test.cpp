// tunables_for_huge_pages: when the executables restart with glibc's huge-page tunable, and
// with what value. (service_huge_pages_test.sh runs the real restart.)

#include "acsmesh/transparent_huge_pages.hpp"

#include <gtest/gtest.h>

namespace acsmesh {
namespace {

constexpr const char* kMadvise = "always [madvise] never\n";

TEST(TransparentHugePages, RestartsWithTheTunableWhereTheKernelWaitsToBeAsked) {
  EXPECT_EQ(tunables_for_huge_pages(nullptr, nullptr, kMadvise), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunables_for_huge_pages("", nullptr, kMadvise), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunables_for_huge_pages(nullptr, "1", kMadvise), "glibc.malloc.hugetlb=1");
}

TEST(TransparentHugePages, KeepsTheOtherTunables) {
  EXPECT_EQ(tunables_for_huge_pages("glibc.malloc.arena_max=2", nullptr, kMadvise),
            "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1");
}

TEST(TransparentHugePages, LeavesAUsersChoiceAndOtherKernelModesAlone) {
  EXPECT_FALSE(tunables_for_huge_pages("glibc.malloc.hugetlb=0", nullptr, kMadvise));
  EXPECT_FALSE(tunables_for_huge_pages("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1", nullptr,
                                       kMadvise));
  EXPECT_FALSE(tunables_for_huge_pages(nullptr, "0", kMadvise));
  EXPECT_FALSE(tunables_for_huge_pages(nullptr, nullptr, "[always] madvise never\n"));
  EXPECT_FALSE(tunables_for_huge_pages(nullptr, nullptr, "always madvise [never]\n"));
  EXPECT_FALSE(tunables_for_huge_pages(nullptr, nullptr, ""));  // no THP in this kernel
}

}  // namespace
}  // namespace acsmesh
