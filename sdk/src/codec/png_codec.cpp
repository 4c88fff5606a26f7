// libpng reports errors through png_error, which longjmps to png_jmpbuf (abort() if none is
// set). WriteStep sets it and holds no C++ object with a destructor; the output vector's
// growth, which can throw, is caught inside the write callback and turned into png_error
// outside the handler.
#include "intentnav/codec/png_codec.h"

#include <cstdio>
#include <new>
#include <string>

#include <png.h>
#include <zlib.h>

namespace intentnav::codec {
namespace {

struct Writer {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::vector<uint8_t>* out = nullptr;
  std::string message;  // filled by OnError before the longjmp
  bool out_of_memory = false;
};

void OnError(png_structp png, png_const_charp message) {
  auto* w = static_cast<Writer*>(png_get_error_ptr(png));
  try {
    w->message = message;
  } catch (...) {  // keep the previous message
  }
  png_longjmp(png, 1);
}

void OnWarning(png_structp, png_const_charp) {}

void OnWrite(png_structp png, png_bytep data, png_size_t size) {
  auto* w = static_cast<Writer*>(png_get_io_ptr(png));
  bool failed = false;
  try {
    w->out->insert(w->out->end(), data, data + size);
  } catch (...) {
    failed = true;
  }
  if (failed) {
    w->out_of_memory = true;
    png_error(png, "out of memory");
  }
}

void OnFlush(png_structp) {}

// OpenCV 4.6's PngEncoder::write with no parameters: filter SUB, zlib level 1 (Z_BEST_SPEED),
// strategy Z_RLE, 8-bit RGB, no interlacing, libpng's default chunks only.
bool WriteStep(Writer* w, const cv::Mat& image, ChannelOrder order) {
  if (setjmp(png_jmpbuf(w->png)) != 0) return false;
  png_set_write_fn(w->png, w, OnWrite, OnFlush);
  png_set_filter(w->png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(w->png, Z_BEST_SPEED);
  png_set_compression_strategy(w->png, Z_RLE);
  png_set_IHDR(w->png, w->info, static_cast<png_uint_32>(image.cols),
               static_cast<png_uint_32>(image.rows), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(w->png, w->info);
  if (order == ChannelOrder::kBgr) png_set_bgr(w->png);
  for (int y = 0; y < image.rows; ++y) {
    // libpng does not write through the row pointer.
    png_write_row(w->png, const_cast<png_bytep>(image.ptr<png_byte>(y)));
  }
  png_write_end(w->png, w->info);
  return true;
}

}  // namespace

Status EncodePng(const cv::Mat& image, ChannelOrder order, std::vector<uint8_t>* png) {
  if (png == nullptr) return Status(StatusCode::kNullArgument, "PNG output is NULL");
  if (image.empty() || image.type() != CV_8UC3)
    return Status(StatusCode::kUnsupportedEncoding, "PNG input must be 8-bit, 3-channel");
  png->clear();
  Writer w;
  w.out = png;
  w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &w, OnError, OnWarning);
  if (w.png == nullptr) return Status(StatusCode::kOutOfMemory, "cannot create a PNG writer");
  w.info = png_create_info_struct(w.png);
  const bool no_info = w.info == nullptr;
  const bool ok = !no_info && WriteStep(&w, image, order);
  png_destroy_write_struct(&w.png, &w.info);
  if (ok) return Status::Ok();
  png->clear();
  if (no_info || w.out_of_memory)
    return Status(StatusCode::kOutOfMemory, "PNG encoding: out of memory");
  return Status(StatusCode::kInternal, "PNG encoding: " + w.message);
}

Status WritePngFile(const cv::Mat& image, ChannelOrder order, const std::string& path) {
  std::vector<uint8_t> bytes;
  INTENTNAV_RETURN_IF_ERROR(EncodePng(image, order, &bytes));
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return Status(StatusCode::kIo, "cannot open '" + path + "' for writing");
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) return Status(StatusCode::kIo, "cannot write '" + path + "'");
  return Status::Ok();
}

}  // namespace intentnav::codec
