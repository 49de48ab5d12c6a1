#include "harc/semantic_prior/npy.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cstring>

#include "test_dir.hpp"

using namespace harc::semantic_prior;
using harc::semantic_prior::test::error_of;
using ::testing::HasSubstr;

namespace {

FloatGrid sample_grid() {
  FloatGrid g(2, 3);
  for (std::size_t i = 0; i < g.size(); ++i) g.values[i] = 0.5F * static_cast<float>(i) - 1.0F;
  return g;
}

/// A file as NumPy 1.x writes np.zeros((2, 3), np.float32) + data: the header text NumPy
/// produces, padded to 64 bytes.
std::string numpy_bytes(const std::string& dict, int major = 1, std::size_t data_bytes = 24) {
  std::string header = dict;
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  const std::size_t unpadded = 6 + 2 + len_bytes + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(major);
  out += '\0';
  for (std::size_t i = 0; i < len_bytes; ++i)
    out += static_cast<char>((header.size() >> (8 * i)) & 0xff);
  return out + header + std::string(data_bytes, '\0');
}

const std::string kDict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";

}  // namespace

TEST(Npy, WritesTheHeaderNumpyWrites) {
  const std::string bytes = serialise_npy(sample_grid());
  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t header_len =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  const std::string header = bytes.substr(10, header_len);
  EXPECT_EQ(header.substr(0, kDict.size()), kDict);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(bytes.size(), 10 + header_len + 6 * 4);
  // Data is little-endian float32: value 1 is -0.5 = 0xBF000000.
  const std::string one = bytes.substr(10 + header_len + 4, 4);
  EXPECT_EQ(one, std::string("\x00\x00\x00\xbf", 4));
}

TEST(Npy, RoundTripsThroughAFile) {
  harc::semantic_prior::test::TempDir dir;
  const FloatGrid g = sample_grid();
  write_npy(dir.file("a.npy"), g);
  const FloatGrid back = read_npy(dir.file("a.npy"));
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.values, g.values);
}

TEST(Npy, ReadsWhatNumpyWritesInAnyKeyOrderAndVersion2) {
  const FloatGrid a = parse_npy(numpy_bytes(kDict), "a.npy");
  EXPECT_EQ(a.height, 2);
  EXPECT_EQ(a.width, 3);
  const FloatGrid b = parse_npy(
      numpy_bytes("{\"shape\": (2,3), \"fortran_order\": False, \"descr\": \"<f4\"}"), "b.npy");
  EXPECT_EQ(b.width, 3);
  const FloatGrid c = parse_npy(numpy_bytes(kDict, 2), "c.npy");
  EXPECT_EQ(c.height, 2);
}

TEST(Npy, RejectsMalformedFilesNamingTheFileAndTheFault) {
  using E = harc::FormatError;
  EXPECT_THAT(error_of<E>([] { parse_npy("PK\x03\x04 zip", "x.npy"); }),
              HasSubstr("x.npy: not a .npy file"));
  EXPECT_THAT(error_of<E>([] { parse_npy(numpy_bytes(kDict, 4), "x.npy"); }),
              HasSubstr("version 4.0"));
  EXPECT_THAT(
      error_of<E>([] {
        parse_npy(numpy_bytes("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", 1, 48),
                  "x.npy");
      }),
      HasSubstr("dtype '<f8'"));
  EXPECT_THAT(error_of<E>([] {
                parse_npy(numpy_bytes("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }"),
                          "x.npy");
              }),
              HasSubstr("Fortran order"));
  EXPECT_THAT(error_of<E>([] {
                parse_npy(
                    numpy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3), }"),
                    "x.npy");
              }),
              HasSubstr("3-D array"));
  EXPECT_THAT(error_of<E>([] { parse_npy(numpy_bytes(kDict, 1, 20), "x.npy"); }),
              HasSubstr("20 data bytes for shape (2, 3), expected 24"));
  EXPECT_THAT(error_of<E>([] { parse_npy(numpy_bytes(kDict, 1, 28), "x.npy"); }),
              HasSubstr("28 data bytes"));
  EXPECT_THAT(
      error_of<E>([] {
        parse_npy(numpy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), 'x': 1}"),
                  "x.npy");
      }),
      HasSubstr("unknown key 'x'"));
  EXPECT_THAT(
      error_of<E>([] { parse_npy(numpy_bytes("{'descr': '<f4', 'shape': (2, 3)}"), "x.npy"); }),
      HasSubstr("'fortran_order' missing"));
  EXPECT_THAT(
      error_of<E>([] {
        parse_npy(numpy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (0, 3), }", 1, 0),
                  "x.npy");
      }),
      HasSubstr("shape (0, 3)"));
  // A header length pointing past the end of the file.
  std::string truncated = numpy_bytes(kDict).substr(0, 40);
  EXPECT_THAT(error_of<E>([&] { parse_npy(truncated, "x.npy"); }),
              HasSubstr("truncated .npy header"));
  EXPECT_THAT(error_of<harc::IoError>([] { read_npy("/nonexistent/dir/a.npy"); }),
              HasSubstr("/nonexistent/dir/a.npy"));
}
