// Images as the data: URLs of an OpenAI-style image_url part: the BEV render as PNG (lossless:
// its colours are the map's classes), memory frames as JPEG. Both are resized first when the
// options ask for a square size, with the area filter the learned selector uses.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "intentnav/core/status.h"

namespace intentnav::vlm {

enum class ImageFormat { kPng, kJpeg };

// RFC 4648 base64 with padding.
std::string Base64(const unsigned char* data, std::size_t size);

// `rgb`: CV_8UC3 in RGB order, non-empty. `size` 0 keeps it as it is; otherwise the image is
// area-resized to size x size. `quality` is JPEG's (ignored for PNG).
Status ImageDataUrl(const cv::Mat& rgb, ImageFormat format, int size, int quality,
                    std::string* url);

}  // namespace intentnav::vlm
