// The C API's bird's-eye view: the 448 x 448 RGB image the selector sees, rendered on
// demand into a caller buffer or written as a PNG file.
#include <algorithm>
#include <cctype>
#include <string>

#include "capi_internal.h"
#include "intentnav/config/echo.h"
#include "intentnav/intentnav.h"
#include "intentnav/render/bev_renderer.h"
#include "intentnav/runtime/navigator.h"
#include "output_buffer.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

extern "C" {

intentnav_status intentnav_navigator_render_bev(const intentnav_navigator* navigator,
                                                int32_t draw_ids, uint8_t* rgb, size_t capacity,
                                                int32_t* width, int32_t* height) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckImageOutput(rgb, capacity, width, height));
  cv::Mat image;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->RenderBev(draw_ids != 0, &image));
  return Record(navigator, CopyImageToCaller(image, "BEV", rgb, capacity, width, height));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_save_bev_png(const intentnav_navigator* navigator,
                                                  int32_t draw_ids, const char* path) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (path == nullptr) return Fail(navigator, StatusCode::kNullArgument, "path is NULL");
  // The file is a PNG whatever its name (codec::WritePngFile): a name that says otherwise
  // ("bev.jpg", as 0.4 wrote a JPEG for it) is refused, not written mislabelled.
  const std::string file(path);
  std::string ext = file.size() >= 4 ? file.substr(file.size() - 4) : std::string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".png") {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "path " + intentnav::config::Echo(file) + " does not end in .png (PNG only)");
  }
  cv::Mat image;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->RenderBev(draw_ids != 0, &image));
  const Status saved = intentnav::render::SaveBevPng(image, path);
  if (saved.code() == StatusCode::kIo) {
    // The renderer's message quotes the whole path: echo it cut to 64 bytes instead.
    return Fail(navigator, StatusCode::kIo,
                "cannot write the BEV to " + intentnav::config::Echo(file));
  }
  return Record(navigator, saved);
  INTENTNAV_CAPI_END(navigator)
}

}  // extern "C"
