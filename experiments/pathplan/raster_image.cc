#include "pathplan/raster_image.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vfa/assert.h"

namespace vfa::experiments::pathplan {
namespace {

void PutBigEndian32(std::uint32_t value, std::string* out) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<char>((value >> shift) & 0xff));
}

void PutChunk(const char* type, const std::string& data, std::string* out) {
  PutBigEndian32(static_cast<std::uint32_t>(data.size()), out);
  std::string body(type, 4);
  body += data;
  out->append(body);
  const auto crc = static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
  PutBigEndian32(crc, out);
}

void PutLittleEndian16(int value, std::string* out) {
  out->push_back(static_cast<char>(value & 0xff));
  out->push_back(static_cast<char>((value >> 8) & 0xff));
}

// LSB-first bit packing of GIF codes.
class BitWriter {
 public:
  void Put(int code, int bits) {
    buffer_ |= static_cast<std::uint32_t>(code) << count_;
    count_ += bits;
    while (count_ >= 8) {
      bytes_.push_back(static_cast<std::uint8_t>(buffer_ & 0xff));
      buffer_ >>= 8;
      count_ -= 8;
    }
  }
  std::vector<std::uint8_t> Finish() {
    if (count_ > 0) bytes_.push_back(static_cast<std::uint8_t>(buffer_ & 0xff));
    buffer_ = 0;
    count_ = 0;
    return bytes_;
  }

 private:
  std::uint32_t buffer_ = 0;
  int count_ = 0;
  std::vector<std::uint8_t> bytes_;
};

constexpr int kMaxCodes = 4096;

}  // namespace

RasterImage::RasterImage(int width, int height, Rgb background) : width_(width), height_(height) {
  VFA_THROW_UNLESS(width >= 1 && height >= 1 && width <= 8192 && height <= 8192,
                   "RasterImage::RasterImage(): size " << width << " x " << height
                                                       << ", expected 1..8192 each");
  rgb_.resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

Rgb RasterImage::at(int x, int y) const {
  VFA_THROW_UNLESS(x >= 0 && y >= 0 && x < width_ && y < height_,
                   "RasterImage::at(): (" << x << ", " << y << ") outside the image");
  const size_t i = (static_cast<size_t>(y) * width_ + x) * 3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void RasterImage::Set(int x, int y, Rgb color) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const size_t i = (static_cast<size_t>(y) * width_ + x) * 3;
  rgb_[i] = color.r;
  rgb_[i + 1] = color.g;
  rgb_[i + 2] = color.b;
}

void RasterImage::FillRect(int x0, int y0, int x1, int y1, Rgb color) {
  for (int y = std::max(0, y0); y <= std::min(height_ - 1, y1); ++y) {
    for (int x = std::max(0, x0); x <= std::min(width_ - 1, x1); ++x) Set(x, y, color);
  }
}

void RasterImage::FillDisc(double cx, double cy, double radius, Rgb color) {
  const int x0 = static_cast<int>(std::floor(cx - radius));
  const int x1 = static_cast<int>(std::ceil(cx + radius));
  const int y0 = static_cast<int>(std::floor(cy - radius));
  const int y1 = static_cast<int>(std::ceil(cy + radius));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - cx;
      const double dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= radius * radius) Set(x, y, color);
    }
  }
}

void RasterImage::DrawLine(double x0, double y0, double x1, double y1, double width, Rgb color) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(length * 2.0)));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    FillDisc(x0 + t * (x1 - x0), y0 + t * (y1 - y0), 0.5 * width, color);
  }
}

std::string EncodePng(const RasterImage& image) {
  const int w = image.width();
  const int h = image.height();
  std::string raw;
  raw.reserve(static_cast<size_t>(h) * (3 * w + 1));
  const std::vector<std::uint8_t>& rgb = image.rgb();
  for (int y = 0; y < h; ++y) {
    raw.push_back('\0');  // Filter type 0 (none) for every scanline.
    raw.append(reinterpret_cast<const char*>(rgb.data()) + static_cast<size_t>(y) * w * 3,
               static_cast<size_t>(w) * 3);
  }
  uLongf compressed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string compressed(compressed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(compressed.data()), &compressed_size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                9) != Z_OK) {
    throw std::runtime_error("EncodePng(): zlib compress2 failed");
  }
  compressed.resize(compressed_size);
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string header;
  PutBigEndian32(static_cast<std::uint32_t>(w), &header);
  PutBigEndian32(static_cast<std::uint32_t>(h), &header);
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bit, RGB, deflate, filter 0, no interlace
  PutChunk("IHDR", header, &png);
  PutChunk("IDAT", compressed, &png);
  PutChunk("IEND", "", &png);
  return png;
}

std::vector<std::uint8_t> GifLzwEncode(const std::vector<std::uint8_t>& indices,
                                       int min_code_size) {
  VFA_THROW_UNLESS(min_code_size >= 2 && min_code_size <= 8,
                   "GifLzwEncode(): min_code_size is " << min_code_size << ", expected 2..8");
  const int alphabet = 1 << min_code_size;
  const int clear = alphabet;
  const int end_of_information = clear + 1;
  // table[prefix * alphabet + symbol] = code of prefix + symbol, or -1.
  std::vector<int> table(static_cast<size_t>(kMaxCodes) * alphabet, -1);
  BitWriter out;
  int code_size = min_code_size + 1;
  int next = end_of_information + 1;
  out.Put(clear, code_size);
  if (indices.empty()) {
    out.Put(end_of_information, code_size);
    return out.Finish();
  }
  for (std::uint8_t index : indices) {
    VFA_THROW_UNLESS(index < alphabet, "GifLzwEncode(): index " << int{index}
                                                                << " >= 2^min_code_size");
  }
  int prefix = indices[0];
  for (size_t i = 1; i < indices.size(); ++i) {
    const int symbol = indices[i];
    const size_t key = static_cast<size_t>(prefix) * alphabet + symbol;
    if (table[key] >= 0) {
      prefix = table[key];
      continue;
    }
    out.Put(prefix, code_size);
    if (next < kMaxCodes) {
      table[key] = next++;
      // The decoder adds its entries one code later, so it widens when its next code reaches
      // 2^code_size, i.e. when ours passes it.
      if (next > (1 << code_size) && code_size < 12) ++code_size;
    } else {
      out.Put(clear, code_size);
      std::fill(table.begin(), table.end(), -1);
      next = end_of_information + 1;
      code_size = min_code_size + 1;
    }
    prefix = symbol;
  }
  out.Put(prefix, code_size);
  // The decoder adds an entry on reading that last code (the one we never add), and may widen
  // before reading the end-of-information code.
  if (next < kMaxCodes && next + 1 > (1 << code_size) && code_size < 12) ++code_size;
  out.Put(end_of_information, code_size);
  return out.Finish();
}

std::vector<std::uint8_t> GifLzwDecode(const std::vector<std::uint8_t>& codes, int min_code_size) {
  VFA_THROW_UNLESS(min_code_size >= 2 && min_code_size <= 8,
                   "GifLzwDecode(): min_code_size is " << min_code_size << ", expected 2..8");
  const int clear = 1 << min_code_size;
  const int end_of_information = clear + 1;
  std::vector<std::vector<std::uint8_t>> entries;
  auto reset = [&] {
    entries.assign(static_cast<size_t>(end_of_information + 1), {});
    for (int i = 0; i < clear; ++i) entries[static_cast<size_t>(i)] = {static_cast<std::uint8_t>(i)};
  };
  reset();
  std::vector<std::uint8_t> output;
  int code_size = min_code_size + 1;
  int previous = -1;
  size_t bit = 0;
  const size_t total_bits = codes.size() * 8;
  while (bit + static_cast<size_t>(code_size) <= total_bits) {
    int code = 0;
    for (int b = 0; b < code_size; ++b, ++bit) {
      code |= ((codes[bit / 8] >> (bit % 8)) & 1) << b;
    }
    if (code == clear) {
      reset();
      code_size = min_code_size + 1;
      previous = -1;
      continue;
    }
    if (code == end_of_information) return output;
    const int next = static_cast<int>(entries.size());
    std::vector<std::uint8_t> current;
    if (code < next && (code < clear || code > end_of_information)) {
      current = entries[static_cast<size_t>(code)];
    } else if (code == next && previous >= 0) {
      current = entries[static_cast<size_t>(previous)];
      current.push_back(current.front());
    } else {
      VFA_THROW_UNLESS(false, "GifLzwDecode(): invalid code " << code << " (next " << next << ")");
    }
    output.insert(output.end(), current.begin(), current.end());
    if (previous >= 0 && next < kMaxCodes) {
      std::vector<std::uint8_t> entry = entries[static_cast<size_t>(previous)];
      entry.push_back(current.front());
      entries.push_back(std::move(entry));
      if (static_cast<int>(entries.size()) == (1 << code_size) && code_size < 12) ++code_size;
    }
    previous = code;
  }
  VFA_THROW_UNLESS(false, "GifLzwDecode(): the stream has no end-of-information code");
  return output;
}

GifAnimation::GifAnimation(int width, int height, std::vector<Rgb> palette)
    : width_(width), height_(height), palette_(std::move(palette)) {
  VFA_THROW_UNLESS(!palette_.empty() && palette_.size() <= 256,
                   "GifAnimation::GifAnimation(): " << palette_.size()
                                                    << " colours, expected 1..256");
  VFA_THROW_UNLESS(width >= 1 && height >= 1 && width <= 65535 && height <= 65535,
                   "GifAnimation::GifAnimation(): bad size " << width << " x " << height);
  while ((1 << min_code_size_) < static_cast<int>(palette_.size())) ++min_code_size_;
  palette_.resize(static_cast<size_t>(1) << min_code_size_);  // GIF tables are powers of two.
}

void GifAnimation::AddFrame(const RasterImage& frame, int delay_centiseconds) {
  VFA_THROW_UNLESS(frame.width() == width_ && frame.height() == height_,
                   "GifAnimation::AddFrame(): frame is " << frame.width() << " x "
                                                         << frame.height() << ", expected "
                                                         << width_ << " x " << height_);
  std::vector<std::uint8_t> indices(static_cast<size_t>(width_) * height_);
  Rgb last = palette_[0];
  std::uint8_t last_index = 0;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const Rgb c = frame.at(x, y);
      if (!(c == last)) {
        const auto it = std::find(palette_.begin(), palette_.end(), c);
        VFA_THROW_UNLESS(it != palette_.end(), "GifAnimation::AddFrame(): pixel (" << x << ", " << y
                                                                                   << ") has a colour outside the palette");
        last = c;
        last_index = static_cast<std::uint8_t>(it - palette_.begin());
      }
      indices[static_cast<size_t>(y) * width_ + x] = last_index;
    }
  }
  frames_.push_back({GifLzwEncode(indices, min_code_size_), std::max(0, delay_centiseconds)});
}

std::string GifAnimation::Encode() const {
  std::string gif = "GIF89a";
  PutLittleEndian16(width_, &gif);
  PutLittleEndian16(height_, &gif);
  gif.push_back(static_cast<char>(0x80 | ((min_code_size_ - 1) << 4) | (min_code_size_ - 1)));
  gif.push_back('\0');  // background colour index
  gif.push_back('\0');  // aspect ratio
  for (const Rgb& c : palette_) {
    gif.push_back(static_cast<char>(c.r));
    gif.push_back(static_cast<char>(c.g));
    gif.push_back(static_cast<char>(c.b));
  }
  // NETSCAPE2.0: loop forever.
  gif += std::string("\x21\xff\x0bNETSCAPE2.0\x03\x01\x00\x00\x00", 19);
  for (const Frame& frame : frames_) {
    gif += std::string("\x21\xf9\x04\x00", 4);  // graphic control: no disposal, no transparency
    PutLittleEndian16(frame.delay, &gif);
    gif += std::string("\x00\x00", 2);
    gif.push_back(',');  // image descriptor
    PutLittleEndian16(0, &gif);
    PutLittleEndian16(0, &gif);
    PutLittleEndian16(width_, &gif);
    PutLittleEndian16(height_, &gif);
    gif.push_back('\0');  // no local table, not interlaced
    gif.push_back(static_cast<char>(min_code_size_));
    for (size_t i = 0; i < frame.codes.size(); i += 255) {
      const size_t n = std::min<size_t>(255, frame.codes.size() - i);
      gif.push_back(static_cast<char>(n));
      gif.append(reinterpret_cast<const char*>(frame.codes.data()) + i, n);
    }
    gif.push_back('\0');  // block terminator
  }
  gif.push_back(';');
  return gif;
}

}  // namespace vfa::experiments::pathplan
