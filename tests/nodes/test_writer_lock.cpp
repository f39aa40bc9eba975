// WriterLock: one writer followed; others refused and, when persistent, a trip; the lapse and
// release (nodes/writer_lock.h).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hdrive/nodes/writer_lock.h"

namespace hdrive::nodes {
namespace {

const SenderId kA{1, 0, 1};
const SenderId kB{2, 5, 9};

TEST(WriterLock, TheFirstObeyedWriterIsFollowedAndOthersAreForeign) {
  WriterLock l({.lapse = 0.01});
  EXPECT_FALSE(l.foreign(kB, 0.0));  // unlocked: anyone may be checked
  EXPECT_TRUE(l.obey(kA, 0.0));      // the first writer
  EXPECT_TRUE(l.locked());
  EXPECT_TRUE(l.foreign(kB, 0.001));
  EXPECT_FALSE(l.foreign(kA, 0.001));
  EXPECT_FALSE(l.obey(kA, 0.001));
  EXPECT_EQ(l.writers(), 1u);
  EXPECT_FALSE(l.tripped());
}

TEST(WriterLock, LapsesAfterTheFollowedWriterFellSilent) {
  WriterLock l({.lapse = 0.01});
  (void)l.obey(kA, 0.0);
  EXPECT_TRUE(l.foreign(kB, 0.01));    // exactly the lapse: still locked
  EXPECT_FALSE(l.foreign(kB, 0.0101)); // past it: free
  EXPECT_TRUE(l.obey(kB, 0.0101));
  EXPECT_EQ(l.writers(), 2u);
  EXPECT_TRUE(l.foreign(kA, 0.011));
}

TEST(WriterLock, APersistentForeignWriterTripsAStrayOneDoesNot) {
  WriterLock l({.lapse = 1.0, .foreign_trip = 0.05, .foreign_gap = 0.25});
  (void)l.obey(kA, 0.0);
  EXPECT_TRUE(l.foreign(kB, 0.1));
  EXPECT_FALSE(l.tripped());
  EXPECT_TRUE(l.foreign(kB, 0.4));     // 0.3 s later: a new run
  EXPECT_FALSE(l.tripped());
  (void)l.obey(kA, 0.45);
  EXPECT_TRUE(l.foreign(kB, 0.449 + 0.05));  // 0.099 s after 0.4: same run, spans >= 0.05
  EXPECT_TRUE(l.tripped());
  l.reset();
  EXPECT_FALSE(l.tripped());
  EXPECT_FALSE(l.locked());
}

TEST(WriterLock, ReleaseFollowsTheNextObeyedWriter) {
  WriterLock l({});
  (void)l.obey(kA, 0.0);
  l.release();
  EXPECT_FALSE(l.foreign(kB, 0.001));
  EXPECT_TRUE(l.obey(kB, 0.001));
  EXPECT_EQ(l.obeyed(), kB);
}

TEST(WriterLock, RefusesAnInvalidConfiguration) {
  EXPECT_THROW(WriterLock({.lapse = 0.0}), std::invalid_argument);
  EXPECT_THROW(WriterLock({.foreign_trip = -1.0}), std::invalid_argument);
  EXPECT_THROW(WriterLock({.foreign_gap = std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive::nodes
