// PNG and GIF writers of the path-planning figures.

#include <zlib.h>

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pathplan/raster_image.h"

namespace vfa::experiments::pathplan {
namespace {

std::uint32_t BigEndian32(const std::string& s, size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

TEST(RasterImageTest, DiscAndBoundsAndErrors) {
  RasterImage image(10, 8, {255, 255, 255});
  image.FillDisc(5.0, 4.0, 1.0, {1, 2, 3});
  EXPECT_EQ(image.at(5, 4), (Rgb{1, 2, 3}));   // pixel centre (5.5, 4.5): 0.71 from the centre
  EXPECT_EQ(image.at(0, 0), (Rgb{255, 255, 255}));
  image.Set(-1, 3, {0, 0, 0});  // ignored, no throw
  EXPECT_THROW(image.at(10, 0), std::invalid_argument);
  EXPECT_THROW(RasterImage(0, 5, {}), std::invalid_argument);
}

TEST(RasterImageTest, PngChunksAndPixelsRoundTrip) {
  RasterImage image(7, 3, {10, 20, 30});
  image.Set(6, 2, {200, 100, 50});
  const std::string png = EncodePng(image);
  ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(BigEndian32(png, 8), 13u);  // IHDR length
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(png, 16), 7u);
  EXPECT_EQ(BigEndian32(png, 20), 3u);
  // The IEND chunk is constant: length 0, "IEND", CRC AE 42 60 82 (PNG specification).
  EXPECT_EQ(png.substr(png.size() - 12), std::string("\0\0\0\0IEND\xae\x42\x60\x82", 12));
  // IDAT inflates to the scanlines: filter byte 0, then RGB.
  const size_t idat = 8 + 25;
  ASSERT_EQ(png.substr(idat + 4, 4), "IDAT");
  const std::uint32_t length = BigEndian32(png, idat);
  std::vector<unsigned char> raw(3 * (7 * 3 + 1));
  uLongf raw_size = raw.size();
  ASSERT_EQ(uncompress(raw.data(), &raw_size,
                       reinterpret_cast<const Bytef*>(png.data() + idat + 8), length),
            Z_OK);
  ASSERT_EQ(raw_size, raw.size());
  EXPECT_EQ(raw[0], 0);
  EXPECT_EQ(raw[1], 10);
  EXPECT_EQ(raw[2], 20);
  EXPECT_EQ(raw[3], 30);
  const size_t last = 2 * 22 + 1 + 6 * 3;
  EXPECT_EQ(raw[last], 200);
  EXPECT_EQ(raw[last + 1], 100);
  EXPECT_EQ(raw[last + 2], 50);
  const auto crc = static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(png.data() + idat + 4), length + 4));
  EXPECT_EQ(BigEndian32(png, idat + 8 + length), crc);
}

TEST(GifLzwTest, RoundTripsShortLongAndRandomData) {
  std::mt19937_64 rng(7);
  for (int min_code_size : {2, 3, 8}) {
    const int alphabet = 1 << min_code_size;
    std::vector<std::vector<std::uint8_t>> cases = {{}, {0}, {1, 1, 1, 1, 1, 1, 1}};
    std::vector<std::uint8_t> constant(100000, static_cast<std::uint8_t>(alphabet - 1));
    cases.push_back(constant);
    std::vector<std::uint8_t> random(60000);  // overflows the 4096-code table: clear codes
    for (auto& v : random) v = static_cast<std::uint8_t>(rng() % alphabet);
    cases.push_back(random);
    std::vector<std::uint8_t> runs;
    for (int i = 0; i < 20000; ++i) runs.push_back(static_cast<std::uint8_t>((i / 37) % alphabet));
    cases.push_back(runs);
    for (const auto& data : cases) {
      EXPECT_EQ(GifLzwDecode(GifLzwEncode(data, min_code_size), min_code_size), data)
          << "min_code_size " << min_code_size << ", " << data.size() << " symbols";
    }
  }
  // By hand: 2-bit symbols "0 0 0 0" -> clear(4) 0 6 0 in 3 bits, then eoi(5) in 4 bits (the
  // decoder's table reaches 8 entries on the last 0). LSB first: 001 000 011 000 1010 ->
  // bytes 0x84 0x51.
  EXPECT_EQ(GifLzwEncode({0, 0, 0, 0}, 2), (std::vector<std::uint8_t>{0x84, 0x51}));
  // "0 1 2 3 0 1": codes clear 0 1 2 3 6(=01) eoi; the width grows to 4 bits after code 2.
  EXPECT_EQ(GifLzwDecode(GifLzwEncode({0, 1, 2, 3, 0, 1}, 2), 2),
            (std::vector<std::uint8_t>{0, 1, 2, 3, 0, 1}));
  EXPECT_THROW(GifLzwEncode({4}, 2), std::invalid_argument);
  EXPECT_THROW(GifLzwDecode({0xff, 0xff}, 2), std::invalid_argument);
}

TEST(GifAnimationTest, HeaderFramesAndPaletteCheck) {
  GifAnimation gif(4, 3, {{0, 0, 0}, {255, 255, 255}, {255, 0, 0}});
  RasterImage frame(4, 3, {255, 255, 255});
  frame.Set(1, 1, {255, 0, 0});
  gif.AddFrame(frame, 10);
  gif.AddFrame(frame, 20);
  EXPECT_EQ(gif.num_frames(), 2);
  const std::string bytes = gif.Encode();
  EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
  EXPECT_EQ(static_cast<unsigned char>(bytes[6]), 4);
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), 3);
  EXPECT_EQ(bytes.back(), ';');
  EXPECT_NE(bytes.find("NETSCAPE2.0"), std::string::npos);
  RasterImage other(4, 3, {1, 2, 3});
  EXPECT_THROW(gif.AddFrame(other, 10), std::invalid_argument);  // colour not in the palette
  EXPECT_THROW(gif.AddFrame(RasterImage(5, 3, {0, 0, 0}), 10), std::invalid_argument);
  EXPECT_THROW(GifAnimation(4, 3, {}), std::invalid_argument);
}

}  // namespace
}  // namespace vfa::experiments::pathplan
