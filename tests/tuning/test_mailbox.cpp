// The mailbox's slot cycle, and a two-thread run in which every posted value is answered once, in
// order, with its own answer (run under ThreadSanitizer in a sanitizer build).
#include <gtest/gtest.h>

#include <thread>

#include "hdrive/tuning/mailbox.h"

namespace hdrive::tuning {
namespace {

struct Value {
  int n = 0;
  double payload[8]{};
};

TEST(TuningMailbox, SlotCycle) {
  Mailbox<Value, int> box;
  EXPECT_EQ(box.pending(), nullptr);
  EXPECT_FALSE(box.take_answer());
  ASSERT_TRUE(box.post(Value{1, {}}));
  EXPECT_TRUE(box.busy());
  EXPECT_FALSE(box.post(Value{2, {}})) << "a second value must wait for the first's answer";
  ASSERT_NE(box.pending(), nullptr);
  EXPECT_EQ(box.pending()->n, 1);
  EXPECT_FALSE(box.take_answer());
  box.answer(10);
  EXPECT_EQ(box.pending(), nullptr);
  EXPECT_FALSE(box.post(Value{2, {}})) << "the answer is not taken yet";
  EXPECT_EQ(box.take_answer(), 10);
  EXPECT_FALSE(box.busy());
  EXPECT_TRUE(box.post(Value{2, {}}));
}

TEST(TuningMailbox, TwoThreads) {
  Mailbox<Value, int> box;
  constexpr int kCount = 2000;
  std::thread loop([&] {
    int served = 0;
    while (served < kCount) {
      if (const Value* v = box.pending()) {
        box.answer(v->n * 2 + static_cast<int>(v->payload[7]));
        ++served;
      }
    }
  });
  for (int i = 0; i < kCount; ++i) {
    Value v{i, {}};
    v.payload[7] = 1.0;
    while (!box.post(v)) {
    }
    std::optional<int> a;
    while (!(a = box.take_answer())) {
    }
    EXPECT_EQ(*a, 2 * i + 1);
  }
  loop.join();
}

}  // namespace
}  // namespace hdrive::tuning
