// LibraryCache: hits share one parsed library, the least recently used entry is the one evicted, and
// an evicted version is read again from the store, unchanged.
#include "server/core/library_cache.h"

#include <gtest/gtest.h>

#include "server/core/core_test_support.h"

namespace comot {
namespace {

class LibraryCacheTest : public CoreTest {
 protected:
  // Versions 1 (robust transfer) and 2 (the paper's), which differ, and 3, a copy of 1.
  void StoreThreeVersions() {
    IngestPresetWindows();
    ASSERT_TRUE(core().libraries().RebuildLibrary(kSphero, {}, true).ok());
    LibraryOptions paper;
    paper.transfer.mode = TransferMode::kPaper;
    ASSERT_TRUE(core().libraries().RebuildLibrary(kSphero, paper, false).ok());
    Result<ExportedLibrary> v1 = core().libraries().ExportLibrary(kSphero, 1);
    ASSERT_TRUE(v1.ok()) << v1.status().message();
    ASSERT_TRUE(core().libraries().ImportLibrary(kSphero, v1->library_json, false).ok());
  }

  std::shared_ptr<const TransferLibrary> Get(LibraryCache& cache, int version) {
    Result<std::shared_ptr<const TransferLibrary>> library = cache.Get(kSphero, version);
    EXPECT_TRUE(library.ok()) << library.status().message();
    return library.ok() ? *library : nullptr;
  }

  std::string StoredJson(int version) { return store().GetLibraryVersion(kSphero, version)->library_json; }
};

TEST_F(LibraryCacheTest, EvictsTheLeastRecentlyUsedAndReadsItAgainUnchanged) {
  StoreThreeVersions();
  ASSERT_NE(StoredJson(1), StoredJson(2));
  LibraryCache cache(store(), 2);
  const std::shared_ptr<const TransferLibrary> v1 = Get(cache, 1);
  const std::shared_ptr<const TransferLibrary> v2 = Get(cache, 2);
  ASSERT_TRUE(v1 && v2);
  EXPECT_EQ(Get(cache, 1), v1);  // a hit, and 1 is now more recent than 2

  const std::shared_ptr<const TransferLibrary> v3 = Get(cache, 3);  // evicts 2
  EXPECT_EQ(Get(cache, 1), v1);
  const std::shared_ptr<const TransferLibrary> v2_again = Get(cache, 2);  // read again; evicts 3
  ASSERT_TRUE(v2_again);
  EXPECT_NE(v2_again, v2);
  EXPECT_EQ(v2_again->ToJson(), StoredJson(2));
  EXPECT_EQ(v2_again->options.transfer.mode, TransferMode::kPaper);
  EXPECT_EQ(Get(cache, 2), v2_again);
  EXPECT_NE(Get(cache, 3), v3);
}

TEST_F(LibraryCacheTest, AnUnknownVersionIsNotFoundAndEvictsNothing) {
  StoreThreeVersions();
  LibraryCache cache(store(), 2);
  const std::shared_ptr<const TransferLibrary> v1 = Get(cache, 1);
  const std::shared_ptr<const TransferLibrary> v2 = Get(cache, 2);
  EXPECT_EQ(cache.Get(kSphero, 9).status().code(), Status::Code::kNotFound);
  EXPECT_EQ(cache.Get("roomba", 1).status().code(), Status::Code::kNotFound);
  EXPECT_EQ(Get(cache, 1), v1);
  EXPECT_EQ(Get(cache, 2), v2);
}

}  // namespace
}  // namespace comot
