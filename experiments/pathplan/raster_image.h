#pragma once

// Minimal raster output for the path-planning figures: an RGB canvas with discs and lines, PNG
// (zlib from Debian for the deflate stream) and animated GIF (its LZW coder written here; no
// image library is among the project's dependencies).

#include <cstdint>
#include <string>
#include <vector>

namespace vfa::experiments::pathplan {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

class RasterImage {
 public:
  /// @throws std::invalid_argument unless 1 <= width, height <= 8192.
  RasterImage(int width, int height, Rgb background);
  int width() const { return width_; }
  int height() const { return height_; }
  Rgb at(int x, int y) const;  ///< @throws std::invalid_argument outside the image.
  void Set(int x, int y, Rgb color);  ///< Ignores pixels outside the image.
  void FillRect(int x0, int y0, int x1, int y1, Rgb color);  ///< Inclusive corners, clipped.
  /// Pixels whose centre lies within `radius` of (cx, cy) (pixel units, y down).
  void FillDisc(double cx, double cy, double radius, Rgb color);
  /// A line of the given width (pixel units).
  void DrawLine(double x0, double y0, double x1, double y1, double width, Rgb color);
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }  ///< Row-major, 3 per pixel.

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> rgb_;
};

/// The PNG file bytes (8-bit RGB, no interlace). @throws std::runtime_error if zlib fails.
std::string EncodePng(const RasterImage& image);

/// GIF's variable-width LZW of palette indices (each < 2^min_code_size), as the code stream
/// before sub-blocking; and its inverse (for tests). @throws std::invalid_argument on an index
/// out of range, min_code_size outside [2, 8] or (decoder) a corrupt stream.
std::vector<std::uint8_t> GifLzwEncode(const std::vector<std::uint8_t>& indices, int min_code_size);
std::vector<std::uint8_t> GifLzwDecode(const std::vector<std::uint8_t>& codes, int min_code_size);

/// An animated GIF89a (global palette, looping). Frames must use colours of the palette.
class GifAnimation {
 public:
  /// @throws std::invalid_argument if the palette has 0 or more than 256 colours.
  GifAnimation(int width, int height, std::vector<Rgb> palette);
  /// @throws std::invalid_argument if the frame's size differs or a pixel's colour is not in
  /// the palette.
  void AddFrame(const RasterImage& frame, int delay_centiseconds);
  int num_frames() const { return static_cast<int>(frames_.size()); }
  std::string Encode() const;

 private:
  int width_;
  int height_;
  std::vector<Rgb> palette_;
  int min_code_size_ = 2;
  struct Frame {
    std::vector<std::uint8_t> codes;
    int delay = 10;
  };
  std::vector<Frame> frames_;
};

}  // namespace vfa::experiments::pathplan
