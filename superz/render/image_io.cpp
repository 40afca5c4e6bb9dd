// Implements render/image.h: PNG (libpng, 8-bit sRGB, straight alpha), PFM (float RGB), OpenEXR
// (float RGBA).
#include <png.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "superz/base/check.h"
#include "superz/base/output_file.h"
#include "superz/render/image.h"
#include "superz/render/srgb.h"

namespace superz {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

// libpng's output, collected in memory: the file is then written in one checked piece.
void AppendPngBytes(png_structp png, png_bytep data, png_size_t size) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), size);
}

void WritePng(const std::filesystem::path& path, const Image& im) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path.string() + ": libpng could not start");
  }
  std::string bytes;
  std::vector<png_byte> row(std::size_t(im.width) * 4);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path.string() + ": libpng failed while encoding");
  }
  png_set_write_fn(png, &bytes, AppendPngBytes, nullptr);
  png_set_IHDR(png, info, im.width, im.height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const float* p = im.pixel(x, y);
      const double a = std::clamp(double(p[3]), 0.0, 1.0);
      // PNG holds straight alpha: un-premultiply.
      for (int c = 0; c < 3; ++c) {
        const double v = a > 0 ? p[c] / a : 0.0;
        row[x * 4 + c] = LinearToSrgb8(v);
      }
      row[x * 4 + 3] = png_byte(std::lround(255.0 * a));
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  WriteFileAtomically(path, bytes);
}

Image ReadPng(const std::filesystem::path& path) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path.string() + ": cannot open for reading");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path.string() + ": libpng could not start");
  }
  Image im;
  std::vector<png_byte> row;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path.string() + ": not a readable PNG file");
  }
  png_init_io(png, f.get());
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  const int w = int(png_get_image_width(png, info)), h = int(png_get_image_height(png, info));
  im = Image(w, h);
  row.resize(png_get_rowbytes(png, info));
  for (int y = 0; y < h; ++y) {
    png_read_row(png, row.data(), nullptr);
    for (int x = 0; x < w; ++x) {
      float* p = im.pixel(x, y);
      const double a = row[x * 4 + 3] / 255.0;
      for (int c = 0; c < 3; ++c) p[c] = float(Srgb8ToLinear(row[x * 4 + c]) * a);
      p[3] = float(a);
    }
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return im;
}

// PFM: "PF\n W H\n -1\n" then little-endian float RGB rows from the bottom up. No alpha.
void WritePfm(const std::filesystem::path& path, const Image& im) {
  std::string bytes =
      "PF\n" + std::to_string(im.width) + " " + std::to_string(im.height) + "\n-1\n";
  std::vector<float> row(std::size_t(im.width) * 3);
  for (int y = im.height - 1; y >= 0; --y) {
    for (int x = 0; x < im.width; ++x)
      for (int c = 0; c < 3; ++c) row[x * 3 + c] = im.pixel(x, y)[c];
    bytes.append(reinterpret_cast<const char*>(row.data()), row.size() * 4);
  }
  WriteFileAtomically(path, bytes);
}

Image ReadPfm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  in >> magic >> w >> h >> scale;
  in.get();
  if (magic != "PF" || w <= 0 || h <= 0 || scale >= 0)
    throw InputError(path.string() +
                     ": expected a little-endian colour PFM header \"PF W H -1\"; "
                     "got \"" +
                     magic + "\"");
  Image im(w, h);
  std::vector<float> row(std::size_t(w) * 3);
  for (int y = h - 1; y >= 0; --y) {
    in.read(reinterpret_cast<char*>(row.data()), std::streamsize(row.size() * 4));
    if (!in) throw InputError(path.string() + ": file ends before row " + std::to_string(y));
    for (int x = 0; x < w; ++x) {
      float* p = im.pixel(x, y);
      for (int c = 0; c < 3; ++c) p[c] = row[x * 3 + c];
      p[3] = 1.0f;
    }
  }
  return im;
}

void WriteExr(const std::filesystem::path& path, const Image& im) {
  Imf::StdOSStream stream;
  try {
    Imf::Header header(im.width, im.height);
    const char* names[4] = {"R", "G", "B", "A"};
    for (const char* n : names) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(stream, header);  // finishes the stream when it goes
    Imf::FrameBuffer fb;
    const std::size_t xs = 4 * sizeof(float), ys = xs * im.width;
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, (char*)(im.rgba.data() + c), xs, ys));
    file.setFrameBuffer(fb);
    file.writePixels(im.height);
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": OpenEXR could not encode the image: " + e.what());
  }
  WriteFileAtomically(path, stream.str());
}

Image ReadExr(const std::filesystem::path& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    Image im(w, h);
    Imf::FrameBuffer fb;
    const std::size_t xs = 4 * sizeof(float), ys = xs * w;
    char* base = (char*)(im.rgba.data()) - (dw.min.x * xs + dw.min.y * ys);
    const char* names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c],
                Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys, 1, 1, c == 3 ? 1.0 : 0.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return im;
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": OpenEXR read failed: " + e.what());
  }
}

}  // namespace

void WriteImage(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != std::size_t(image.width) * image.height * 4)
    throw InputError(path.string() + ": image is " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " with " + std::to_string(image.rgba.size()) +
                     " values; expected a non-empty image with 4 values a pixel");
  const std::string ext = Lower(path.extension().string());
  if (ext == ".png") return WritePng(path, image);
  if (ext == ".pfm") return WritePfm(path, image);
  if (ext == ".exr") return WriteExr(path, image);
  throw InputError(path.string() + ": unknown image extension \"" + ext +
                   "\", expected .png, .pfm or .exr");
}

Image ReadImage(const std::filesystem::path& path) {
  const std::string ext = Lower(path.extension().string());
  if (ext == ".png") return ReadPng(path);
  if (ext == ".pfm") return ReadPfm(path);
  if (ext == ".exr") return ReadExr(path);
  throw InputError(path.string() + ": unknown image extension \"" + ext +
                   "\", expected .png, .pfm or .exr");
}

}  // namespace superz
