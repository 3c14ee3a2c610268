// The CDR the bag tool reads without the message types.
#include <gtest/gtest.h>

#include "bag/cdr.h"

namespace evoloop::bag {
namespace {

TEST(BagCdr, HeaderStampOfBothByteOrders) {
  // sec = 1585866235 (0x5E8665FB), nanosec = 112411371 (0x06B342EB), then a frame_id.
  const std::vector<uint8_t> little{0x00, 0x01, 0x00, 0x00, 0xFB, 0x65, 0x86, 0x5E, 0xEB,
                                    0x42, 0xB3, 0x06, 0x01, 0x00, 0x00, 0x00, 0x00};
  const std::vector<uint8_t> big{0x00, 0x00, 0x00, 0x00, 0x5E, 0x86,
                                 0x65, 0xFB, 0x06, 0xB3, 0x42, 0xEB};
  EXPECT_EQ(HeaderStampNs(little), 1585866235112411371);
  EXPECT_EQ(HeaderStampNs(big), 1585866235112411371);
  EXPECT_FALSE(HeaderStampNs(std::vector<uint8_t>{0x00, 0x01, 0x00, 0x00, 1, 2, 3}));
  EXPECT_FALSE(HeaderStampNs(std::vector<uint8_t>{0x00, 0x07, 0x00, 0x00, 1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(BagCdr, ClockEncodesAsRos2Does) {
  const std::vector<uint8_t> clock = EncodeClock(1'500'000'001);
  EXPECT_EQ(clock, (std::vector<uint8_t>{0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x65,
                                         0xCD, 0x1D}));
  EXPECT_EQ(HeaderStampNs(clock), 1'500'000'001);  // Clock's first field is a Time too
  EXPECT_EQ(HeaderStampNs(EncodeClock(-1)), -1);
}

TEST(BagCdr, HeaderStampRewrittenInPlaceInBothByteOrders) {
  std::vector<uint8_t> little{0x00, 0x01, 0x00, 0x00, 0xFB, 0x65, 0x86, 0x5E, 0xEB,
                              0x42, 0xB3, 0x06, 0x01, 0x00, 0x00, 0x00, 0x00};
  std::vector<uint8_t> big{0x00, 0x00, 0x00, 0x00, 0x5E, 0x86, 0x65, 0xFB, 0x06, 0xB3, 0x42, 0xEB};
  const std::vector<uint8_t> little_tail(little.begin() + 12, little.end());
  ASSERT_TRUE(SetHeaderStampNs(little, 61'000'000'007));
  ASSERT_TRUE(SetHeaderStampNs(big, -1));
  EXPECT_EQ(HeaderStampNs(little), 61'000'000'007);
  EXPECT_EQ(HeaderStampNs(big), -1);  // sec -1, nanosec 999999999
  EXPECT_EQ(big, (std::vector<uint8_t>{0x00, 0x00, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0x3B, 0x9A,
                                       0xC9, 0xFF}));
  EXPECT_EQ(std::vector<uint8_t>(little.begin() + 12, little.end()), little_tail);
  std::vector<uint8_t> short_one{0x00, 0x01, 0x00, 0x00, 1, 2, 3};
  EXPECT_FALSE(SetHeaderStampNs(short_one, 5));
  EXPECT_EQ(short_one, (std::vector<uint8_t>{0x00, 0x01, 0x00, 0x00, 1, 2, 3}));
}

TEST(BagCdr, StringPayload) {
  const std::vector<uint8_t> hello{0x00, 0x01, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 'h', 'i', 0};
  EXPECT_EQ(DecodeString(hello), "hi");
  std::vector<uint8_t> no_nul = hello;
  no_nul.back() = 'x';
  EXPECT_FALSE(DecodeString(no_nul));
  std::vector<uint8_t> too_long = hello;
  too_long[4] = 9;
  EXPECT_FALSE(DecodeString(too_long));
}

}  // namespace
}  // namespace evoloop::bag
