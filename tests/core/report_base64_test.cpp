#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/report/base64.hpp"

namespace sb::report {
namespace {

TEST(ReportBase64, EncodesRfc4648TestVectors) {
  // RFC 4648 section 10.
  EXPECT_EQ(base64_encode(std::string_view("")), "");
  EXPECT_EQ(base64_encode(std::string_view("f")), "Zg==");
  EXPECT_EQ(base64_encode(std::string_view("fo")), "Zm8=");
  EXPECT_EQ(base64_encode(std::string_view("foo")), "Zm9v");
  EXPECT_EQ(base64_encode(std::string_view("foob")), "Zm9vYg==");
  EXPECT_EQ(base64_encode(std::string_view("fooba")), "Zm9vYmE=");
  EXPECT_EQ(base64_encode(std::string_view("foobar")), "Zm9vYmFy");
}

TEST(ReportBase64, RoundTripsEveryByteValue) {
  std::vector<std::uint8_t> bytes;
  for (int i = 0; i < 256 * 3 + 1; ++i) bytes.push_back(static_cast<std::uint8_t>(i * 7 + 3));
  const std::string text = base64_encode(bytes);
  EXPECT_EQ(text.size(), (bytes.size() + 2) / 3 * 4);
  EXPECT_EQ(text.find_first_of("\r\n "), std::string::npos);
  EXPECT_EQ(base64_decode(text), bytes);
  EXPECT_EQ(base64_encode(std::vector<std::uint8_t>{0xFB, 0xFF}), "+/8=");
}

TEST(ReportBase64, DecodeRejectsMalformedText) {
  EXPECT_EQ(base64_decode("Zm9vYg=="), (std::vector<std::uint8_t>{'f', 'o', 'o', 'b'}));
  EXPECT_THROW(base64_decode("Zm9"), InputError);
  EXPECT_THROW(base64_decode("Zm9*"), InputError);
  EXPECT_THROW(base64_decode("Zg=a"), InputError);
  EXPECT_THROW(base64_decode("Zg==Zm9v"), InputError);
}

}  // namespace
}  // namespace sb::report
