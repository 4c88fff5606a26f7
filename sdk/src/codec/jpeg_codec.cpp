// libjpeg reports errors through error_exit, whose default calls exit(). Here it longjmps
// back to the setjmp in the function that called into libjpeg. Those functions (the
// *Step helpers) hold no C++ object with a destructor between setjmp and the calls, and
// everything that must survive a longjmp lives in the Codec structs outside their frames.
#include "intentnav/codec/jpeg_codec.h"

#include <csetjmp>
#include <cstdio>  // jpeglib.h needs FILE and size_t first
#include <cstdlib>
#include <cstring>
#include <string>

#include <jerror.h>
#include <jpeglib.h>

namespace intentnav::codec {
namespace {

struct ErrorManager {
  jpeg_error_mgr pub;  // first: libjpeg sees a jpeg_error_mgr*
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void ErrorExit(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  err->pub.format_message(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

// Warnings and trace messages are counted (num_warnings) but never printed.
void OutputMessage(j_common_ptr) {}

void InitErrors(ErrorManager* err) {
  jpeg_std_error(&err->pub);
  err->pub.error_exit = ErrorExit;
  err->pub.output_message = OutputMessage;
  err->message[0] = '\0';
}

Status LibraryError(const ErrorManager& err, StatusCode code, const char* what) {
  if (err.pub.msg_code == JERR_OUT_OF_MEMORY)
    return Status(StatusCode::kOutOfMemory, std::string(what) + ": " + err.message);
  return Status(code, std::string(what) + ": " + err.message);
}

// ---- encoding

struct Encoder {
  jpeg_compress_struct cinfo;
  ErrorManager err;
  unsigned char* out = nullptr;  // jpeg_mem_dest's malloc'd buffer
  unsigned long out_size = 0;    // NOLINT(runtime/int): libjpeg's type
};

// OpenCV 4.6's JpegEncoder::write: jpeg_set_defaults (JFIF, 4:2:0, standard tables),
// jpeg_set_quality(q, baseline), one scanline at a time.
bool EncodeStep(Encoder* e, const cv::Mat& image, J_COLOR_SPACE space, int quality) {
  if (setjmp(e->err.jump) != 0) return false;
  jpeg_create_compress(&e->cinfo);
  jpeg_mem_dest(&e->cinfo, &e->out, &e->out_size);
  e->cinfo.image_width = static_cast<JDIMENSION>(image.cols);
  e->cinfo.image_height = static_cast<JDIMENSION>(image.rows);
  e->cinfo.input_components = 3;
  e->cinfo.in_color_space = space;
  jpeg_set_defaults(&e->cinfo);
  e->cinfo.restart_interval = 0;
  jpeg_set_quality(&e->cinfo, quality, TRUE);
  jpeg_start_compress(&e->cinfo, TRUE);
  for (int y = 0; y < image.rows; ++y) {
    // libjpeg does not write through the row pointer.
    JSAMPROW row = const_cast<JSAMPROW>(image.ptr<JSAMPLE>(y));
    jpeg_write_scanlines(&e->cinfo, &row, 1);
  }
  jpeg_finish_compress(&e->cinfo);
  return true;
}

// ---- decoding

// OpenCV's suspending in-memory source: running out of data suspends libjpeg (a truncated
// stream fails) instead of inserting a fake EOI and decoding gray as jpeg_mem_src does.
struct Source {
  jpeg_source_mgr pub;
  const uint8_t* data = nullptr;
  std::size_t size = 0;
};

void InitSource(j_decompress_ptr) {}
void TermSource(j_decompress_ptr) {}
boolean FillInputBuffer(j_decompress_ptr) { return FALSE; }
void SkipInputData(j_decompress_ptr cinfo, long num_bytes) {  // NOLINT(runtime/int)
  jpeg_source_mgr* src = cinfo->src;
  if (num_bytes <= 0) return;
  if (static_cast<std::size_t>(num_bytes) > src->bytes_in_buffer) {
    src->next_input_byte += src->bytes_in_buffer;
    src->bytes_in_buffer = 0;
  } else {
    src->next_input_byte += num_bytes;
    src->bytes_in_buffer -= static_cast<std::size_t>(num_bytes);
  }
}

struct Decoder {
  jpeg_decompress_struct cinfo;
  ErrorManager err;
  Source source;
  bool created = false;
};

enum class Step { kOk, kError, kSuspended, kRefused, kNoEnd };

Step HeaderStep(Decoder* d, J_COLOR_SPACE out_space) {
  if (setjmp(d->err.jump) != 0) return Step::kError;
  d->created = true;  // destroying a zeroed or partly created struct is safe
  jpeg_create_decompress(&d->cinfo);
  d->source.pub.init_source = InitSource;
  d->source.pub.fill_input_buffer = FillInputBuffer;
  d->source.pub.skip_input_data = SkipInputData;
  d->source.pub.resync_to_restart = jpeg_resync_to_restart;
  d->source.pub.term_source = TermSource;
  d->source.pub.next_input_byte = d->source.data;
  d->source.pub.bytes_in_buffer = d->source.size;
  d->cinfo.src = &d->source.pub;
  if (jpeg_read_header(&d->cinfo, TRUE) != JPEG_HEADER_OK) return Step::kSuspended;
  if (d->cinfo.num_components == 4) return Step::kRefused;  // CMYK / YCCK
  d->cinfo.out_color_space = out_space;
  d->cinfo.out_color_components = 3;
  jpeg_calc_output_dimensions(&d->cinfo);
  return Step::kOk;
}

Step PixelsStep(Decoder* d, uint8_t* pixels, std::size_t step, int rows) {
  if (setjmp(d->err.jump) != 0) return Step::kError;
  if (!jpeg_start_decompress(&d->cinfo)) return Step::kSuspended;
  for (int y = 0; y < rows; ++y) {
    JSAMPROW row = pixels + static_cast<std::size_t>(y) * step;
    if (jpeg_read_scanlines(&d->cinfo, &row, 1) != 1) return Step::kSuspended;
  }
  // Read on to EOI: entropy-coded data that ends before its segment does ("extraneous
  // bytes") is a warning only found here. OpenCV ignores this step's outcome; a stream
  // without EOI or with such a warning is refused here.
  if (!jpeg_finish_decompress(&d->cinfo)) return Step::kNoEnd;
  return Step::kOk;
}

Status DecodeInto(Decoder* d, ChannelOrder order, int64_t max_pixels, cv::Mat* image) {
  const J_COLOR_SPACE space = order == ChannelOrder::kRgb ? JCS_EXT_RGB : JCS_EXT_BGR;
  switch (HeaderStep(d, space)) {
    case Step::kOk:
      break;
    case Step::kError:
      return LibraryError(d->err, StatusCode::kUnsupportedEncoding, "not a decodable JPEG");
    case Step::kRefused:
      return Status(StatusCode::kUnsupportedEncoding, "CMYK/YCCK JPEG is not supported");
    case Step::kSuspended:
    case Step::kNoEnd:  // (not returned by HeaderStep)
      return Status(StatusCode::kUnsupportedEncoding, "JPEG stream ends inside its header");
  }
  const int64_t w = d->cinfo.output_width;
  const int64_t h = d->cinfo.output_height;
  if (w <= 0 || h <= 0 || d->cinfo.output_components != 3)
    return Status(StatusCode::kUnsupportedEncoding, "JPEG has no 3-channel image");
  if (w * h > max_pixels) {
    return Status(StatusCode::kUnsupportedEncoding,
                  "JPEG of " + std::to_string(w) + " x " + std::to_string(h) + " px is too large");
  }
  image->create(static_cast<int>(h), static_cast<int>(w), CV_8UC3);
  const Step pixels = PixelsStep(d, image->data, image->step, image->rows);
  if (pixels == Step::kError)
    return LibraryError(d->err, StatusCode::kUnsupportedEncoding, "corrupt JPEG");
  if (pixels == Step::kNoEnd)
    return Status(StatusCode::kUnsupportedEncoding, "truncated JPEG: no end-of-image marker");
  if (pixels != Step::kOk)
    return Status(StatusCode::kUnsupportedEncoding, "truncated JPEG: the image data ends early");
  if (d->err.pub.num_warnings > 0) {
    char message[JMSG_LENGTH_MAX];
    d->err.pub.format_message(reinterpret_cast<j_common_ptr>(&d->cinfo), message);
    return Status(StatusCode::kUnsupportedEncoding,
                  std::string("corrupt JPEG (libjpeg: ") + message + ")");
  }
  return Status::Ok();
}

}  // namespace

Status EncodeJpeg(const cv::Mat& image, ChannelOrder order, int quality,
                  std::vector<uint8_t>* jpeg) {
  if (jpeg == nullptr) return Status(StatusCode::kNullArgument, "JPEG output is NULL");
  if (image.empty() || image.type() != CV_8UC3)
    return Status(StatusCode::kUnsupportedEncoding, "JPEG input must be 8-bit, 3-channel");
  if (quality < 1 || quality > 100)
    return Status(StatusCode::kInvalidArgument, "JPEG quality must be in [1, 100]");
  if (image.cols > JPEG_MAX_DIMENSION || image.rows > JPEG_MAX_DIMENSION) {
    return Status(StatusCode::kUnsupportedEncoding,
                  "JPEG sides are at most " + std::to_string(JPEG_MAX_DIMENSION) + " px");
  }
  Encoder e{};  // zeroed: jpeg_destroy_compress is safe even if creation failed
  InitErrors(&e.err);
  e.cinfo.err = &e.err.pub;
  const bool ok =
      EncodeStep(&e, image, order == ChannelOrder::kRgb ? JCS_EXT_RGB : JCS_EXT_BGR, quality);
  jpeg_destroy_compress(&e.cinfo);
  Status status = ok ? Status::Ok() : LibraryError(e.err, StatusCode::kInternal, "JPEG encoding");
  if (ok) {
    try {
      jpeg->assign(e.out, e.out + e.out_size);
    } catch (const std::bad_alloc&) {
      status = Status(StatusCode::kOutOfMemory, "JPEG output: out of memory");
    }
  }
  std::free(e.out);
  return status;
}

Status DecodeJpeg(const uint8_t* data, std::size_t size, ChannelOrder order, cv::Mat* image,
                  int64_t max_pixels) {
  if (image == nullptr) return Status(StatusCode::kNullArgument, "image output is NULL");
  image->release();
  if (size == 0) return Status(StatusCode::kUnsupportedEncoding, "JPEG input is empty");
  if (data == nullptr) return Status(StatusCode::kNullArgument, "JPEG input is NULL");
  Decoder d{};
  InitErrors(&d.err);
  d.cinfo.err = &d.err.pub;
  d.source.data = data;
  d.source.size = size;
  Status status;
  try {
    status = DecodeInto(&d, order, max_pixels, image);
  } catch (const std::bad_alloc&) {  // cv::Mat::create
    status = Status(StatusCode::kOutOfMemory, "JPEG decoding: out of memory");
  } catch (const cv::Exception& ex) {
    status = Status(StatusCode::kOutOfMemory, std::string("JPEG decoding: ") + ex.what());
  }
  if (d.created) jpeg_destroy_decompress(&d.cinfo);
  if (!status.ok()) image->release();
  return status;
}

}  // namespace intentnav::codec
