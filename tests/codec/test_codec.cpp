// The core's PNG and JPEG codecs (libpng, libjpeg-turbo) against OpenCV 4.6's imgcodecs as
// an independent peer (linked by this test only): byte-identical encodings, identical
// decoded pixels, exact PNG round trips, and hostile inputs that must fail with a status.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "intentnav/candidates/visual_memory.h"
#include "intentnav/codec/jpeg_codec.h"
#include "intentnav/codec/png_codec.h"

namespace intentnav::codec {
namespace {

using Bytes = std::vector<uint8_t>;

// An RGB image with smooth gradients, sharp edges and a noisy band (every code path of the
// encoders: flat blocks, edges, high-frequency content).
cv::Mat Analytic(int rows, int cols, uint32_t seed) {
  cv::Mat rgb(rows, cols, CV_8UC3);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(0, 255);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      cv::Vec3b& p = rgb.at<cv::Vec3b>(r, c);
      if (r % 23 < 3) {
        p = cv::Vec3b(noise(rng), noise(rng), noise(rng));
      } else {
        p[0] = static_cast<uint8_t>((255 * c) / std::max(1, cols - 1));
        p[1] = static_cast<uint8_t>((255 * r) / std::max(1, rows - 1));
        p[2] = ((r / 8 + c / 8) % 2) ? 230 : 20;
      }
    }
  }
  return rgb;
}

cv::Mat ToBgr(const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

bool SamePixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  return cv::norm(a, b, cv::NORM_INF) == 0;
}

Bytes OpenCvJpeg(const cv::Mat& bgr, int quality) {
  std::vector<uchar> out;
  EXPECT_TRUE(cv::imencode(".jpg", bgr, out, {cv::IMWRITE_JPEG_QUALITY, quality}));
  return Bytes(out.begin(), out.end());
}

const std::vector<cv::Size> kSizes = {{1, 1},     {2, 3},     {7, 5},     {8, 8},    {15, 17},
                                      {16, 16},   {17, 1},    {1, 31},    {33, 65},  {160, 120},
                                      {161, 121}, {320, 240}, {333, 251}, {640, 480}};
const std::vector<int> kQualities = {1, 10, 50, 75, 85, 90, 95, 100};

TEST(JpegCodec, BytesEqualOpenCvImencodeAtEveryQualityAndSize) {
  int compared = 0;
  for (const cv::Size& size : kSizes) {
    const cv::Mat rgb = Analytic(size.height, size.width, 7u * size.width + size.height);
    const cv::Mat bgr = ToBgr(rgb);
    for (int q : kQualities) {
      SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height) + " q" +
                   std::to_string(q));
      const Bytes peer = OpenCvJpeg(bgr, q);
      Bytes from_rgb, from_bgr;
      ASSERT_TRUE(EncodeJpeg(rgb, ChannelOrder::kRgb, q, &from_rgb).ok());
      ASSERT_TRUE(EncodeJpeg(bgr, ChannelOrder::kBgr, q, &from_bgr).ok());
      EXPECT_EQ(from_rgb, peer);
      EXPECT_EQ(from_bgr, peer);
      ++compared;
    }
  }
  EXPECT_EQ(compared, static_cast<int>(kSizes.size() * kQualities.size()));
}

TEST(JpegCodec, BytesEqualOpenCvForAView) {
  // A non-continuous region of a larger frame (row stride > width * 3).
  const cv::Mat frame = Analytic(120, 200, 3);
  const cv::Mat view = frame(cv::Rect(13, 9, 101, 77));
  ASSERT_FALSE(view.isContinuous());
  Bytes ours;
  ASSERT_TRUE(EncodeJpeg(view, ChannelOrder::kRgb, 85, &ours).ok());
  EXPECT_EQ(ours, OpenCvJpeg(ToBgr(view), 85));
}

TEST(JpegCodec, DecodedPixelsEqualOpenCvImdecode) {
  for (const cv::Size& size : kSizes) {
    const cv::Mat bgr = ToBgr(Analytic(size.height, size.width, 11u + size.area()));
    for (int q : {10, 85, 100}) {
      SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height) + " q" +
                   std::to_string(q));
      const Bytes jpeg = OpenCvJpeg(bgr, q);
      const cv::Mat peer = cv::imdecode(jpeg, cv::IMREAD_COLOR);
      ASSERT_FALSE(peer.empty());
      cv::Mat ours_bgr, ours_rgb;
      ASSERT_TRUE(DecodeJpeg(jpeg, ChannelOrder::kBgr, &ours_bgr).ok());
      ASSERT_TRUE(DecodeJpeg(jpeg, ChannelOrder::kRgb, &ours_rgb).ok());
      EXPECT_TRUE(SamePixels(ours_bgr, peer));
      EXPECT_TRUE(SamePixels(ours_rgb, ToBgr(peer)));  // RGB <-> BGR is its own inverse
    }
  }
}

TEST(JpegCodec, DecodesOtherEncodingsLikeOpenCv) {
  // Streams this SDK does not write but a JPEG decoder meets: grayscale, progressive,
  // optimised Huffman tables, restart markers, 4:4:4.
  const cv::Mat bgr = ToBgr(Analytic(97, 131, 5));
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  struct Case {
    const char* name;
    cv::Mat image;
    std::vector<int> params;
  };
  const std::vector<Case> cases = {
      {"gray", gray, {cv::IMWRITE_JPEG_QUALITY, 80}},
      {"progressive", bgr, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}},
      {"optimize", bgr, {cv::IMWRITE_JPEG_OPTIMIZE, 1}},
      {"restarts", bgr, {cv::IMWRITE_JPEG_RST_INTERVAL, 3}},
      {"444", bgr, {cv::IMWRITE_JPEG_LUMA_QUALITY, 90, cv::IMWRITE_JPEG_CHROMA_QUALITY, 70}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::vector<uchar> jpeg;
    ASSERT_TRUE(cv::imencode(".jpg", c.image, jpeg, c.params));
    const cv::Mat peer = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    cv::Mat ours;
    ASSERT_TRUE(DecodeJpeg(jpeg.data(), jpeg.size(), ChannelOrder::kBgr, &ours).ok());
    EXPECT_TRUE(SamePixels(ours, peer));
  }
}

TEST(JpegCodec, RoundTripStaysClose) {
  // Smooth gradients: what 4:2:0 at quality 100 keeps within a few levels.
  cv::Mat rgb(120, 160, CV_8UC3);
  for (int r = 0; r < rgb.rows; ++r) {
    for (int c = 0; c < rgb.cols; ++c)
      rgb.at<cv::Vec3b>(r, c) = cv::Vec3b(c * 255 / 159, r * 255 / 119, (r + c) * 255 / 278);
  }
  Bytes jpeg;
  ASSERT_TRUE(EncodeJpeg(rgb, ChannelOrder::kRgb, 100, &jpeg).ok());
  cv::Mat back;
  ASSERT_TRUE(DecodeJpeg(jpeg, ChannelOrder::kRgb, &back).ok());
  ASSERT_EQ(back.size(), rgb.size());
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_LE(cv::norm(rgb, back, cv::NORM_INF), 6.0);
  EXPECT_LE(cv::norm(rgb, back, cv::NORM_L1) / (3.0 * rgb.total()), 1.5);
  // The order is honoured: BGR is the same pixels swapped.
  cv::Mat bgr;
  ASSERT_TRUE(DecodeJpeg(jpeg, ChannelOrder::kBgr, &bgr).ok());
  EXPECT_TRUE(SamePixels(bgr, ToBgr(back)));
}

TEST(JpegCodec, BadArguments) {
  Bytes out;
  const cv::Mat rgb = Analytic(8, 8, 1);
  EXPECT_EQ(EncodeJpeg(rgb, ChannelOrder::kRgb, 85, nullptr).code(), StatusCode::kNullArgument);
  EXPECT_EQ(EncodeJpeg(cv::Mat(), ChannelOrder::kRgb, 85, &out).code(),
            StatusCode::kUnsupportedEncoding);
  EXPECT_EQ(EncodeJpeg(cv::Mat(4, 4, CV_8UC1), ChannelOrder::kRgb, 85, &out).code(),
            StatusCode::kUnsupportedEncoding);
  EXPECT_EQ(EncodeJpeg(cv::Mat(4, 4, CV_8UC4), ChannelOrder::kRgb, 85, &out).code(),
            StatusCode::kUnsupportedEncoding);
  EXPECT_EQ(EncodeJpeg(cv::Mat(4, 4, CV_16UC3), ChannelOrder::kRgb, 85, &out).code(),
            StatusCode::kUnsupportedEncoding);
  EXPECT_EQ(EncodeJpeg(rgb, ChannelOrder::kRgb, 0, &out).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeJpeg(rgb, ChannelOrder::kRgb, 101, &out).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeJpeg(cv::Mat(1, 70000, CV_8UC3, cv::Scalar::all(0)), ChannelOrder::kRgb, 85, &out)
                .code(),
            StatusCode::kUnsupportedEncoding);
  cv::Mat img;
  EXPECT_EQ(DecodeJpeg(nullptr, 10, ChannelOrder::kRgb, &img).code(), StatusCode::kNullArgument);
  const uint8_t byte = 0xFF;
  EXPECT_EQ(DecodeJpeg(&byte, 1, ChannelOrder::kRgb, nullptr).code(), StatusCode::kNullArgument);
}

TEST(JpegCodec, GarbageEmptyAndForeignInputsFail) {
  cv::Mat img(3, 3, CV_8UC3);
  EXPECT_EQ(DecodeJpeg(Bytes{}, ChannelOrder::kRgb, &img).code(), StatusCode::kUnsupportedEncoding);
  EXPECT_TRUE(img.empty());
  std::mt19937 rng(42);
  for (int n : {1, 2, 3, 4, 16, 1000, 100000}) {
    Bytes garbage(n);
    for (auto& b : garbage) b = static_cast<uint8_t>(rng());
    EXPECT_EQ(DecodeJpeg(garbage, ChannelOrder::kRgb, &img).code(),
              StatusCode::kUnsupportedEncoding);
    // The same with a JPEG signature in front: libjpeg parses markers from garbage.
    garbage.insert(garbage.begin(), {0xFF, 0xD8, 0xFF});
    EXPECT_EQ(DecodeJpeg(garbage, ChannelOrder::kRgb, &img).code(),
              StatusCode::kUnsupportedEncoding);
    EXPECT_TRUE(img.empty());
  }
  Bytes png;
  ASSERT_TRUE(EncodePng(Analytic(8, 8, 2), ChannelOrder::kRgb, &png).ok());
  EXPECT_EQ(DecodeJpeg(png, ChannelOrder::kRgb, &img).code(), StatusCode::kUnsupportedEncoding);
}

// Every proper prefix of a valid stream fails with kUnsupportedEncoding (OpenCV decodes
// some of them, the ones cut after the last entropy-coded byte).
TEST(JpegCodec, EveryTruncationFails) {
  Bytes jpeg;
  ASSERT_TRUE(EncodeJpeg(Analytic(40, 56, 4), ChannelOrder::kRgb, 85, &jpeg).ok());
  for (std::size_t n = 0; n < jpeg.size(); ++n) {
    const Bytes cut(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(n));
    cv::Mat ours;
    const Status s = DecodeJpeg(cut, ChannelOrder::kBgr, &ours);
    EXPECT_EQ(s.code(), StatusCode::kUnsupportedEncoding) << n << " bytes: " << s.message();
    EXPECT_TRUE(ours.empty());
  }
  cv::Mat whole;
  EXPECT_TRUE(DecodeJpeg(jpeg, ChannelOrder::kBgr, &whole).ok());
  // Bytes after EOI are not part of the image (as in libjpeg and OpenCV).
  Bytes trailing = jpeg;
  trailing.insert(trailing.end(), {1, 2, 3, 4});
  cv::Mat with_trailing;
  EXPECT_TRUE(DecodeJpeg(trailing, ChannelOrder::kBgr, &with_trailing).ok());
  EXPECT_TRUE(SamePixels(with_trailing, whole));
}

// Flipped bytes anywhere in the stream: never a crash; a decoded result equals OpenCV's.
TEST(JpegCodec, CorruptedBytesFailOrMatchOpenCv) {
  Bytes jpeg;
  ASSERT_TRUE(EncodeJpeg(Analytic(48, 64, 6), ChannelOrder::kRgb, 75, &jpeg).ok());
  std::mt19937 rng(1234);
  int failed = 0, decoded = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Bytes bad = jpeg;
    const int flips = 1 + trial % 4;
    for (int f = 0; f < flips; ++f)
      bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
    cv::Mat ours;
    const Status s = DecodeJpeg(bad, ChannelOrder::kBgr, &ours);
    if (s.ok()) {
      ++decoded;
      const cv::Mat peer = cv::imdecode(bad, cv::IMREAD_COLOR);
      EXPECT_TRUE(SamePixels(ours, peer)) << "trial " << trial;
    } else {
      ++failed;
      EXPECT_EQ(s.code(), StatusCode::kUnsupportedEncoding) << s.message();
    }
  }
  EXPECT_GT(failed, 0);
  std::printf("[codec] 3000 corrupted copies: %d fail, %d decode as OpenCV\n", failed, decoded);
}

TEST(JpegCodec, HeaderClaimingAHugeImageFailsBeforeAllocating) {
  Bytes jpeg;
  ASSERT_TRUE(EncodeJpeg(Analytic(16, 16, 8), ChannelOrder::kRgb, 85, &jpeg).ok());
  // SOF0: FF C0, length (2), precision (1), height (2), width (2).
  std::size_t sof = 0;
  for (std::size_t i = 0; i + 1 < jpeg.size(); ++i) {
    if (jpeg[i] == 0xFF && jpeg[i + 1] == 0xC0) {
      sof = i;
      break;
    }
  }
  ASSERT_GT(sof, 0u);
  Bytes huge = jpeg;
  huge[sof + 5] = 0xFF;
  huge[sof + 6] = 0xDC;  // height 65500
  huge[sof + 7] = 0xFF;
  huge[sof + 8] = 0xDC;  // width 65500
  cv::Mat img;
  const Status s = DecodeJpeg(huge, ChannelOrder::kRgb, &img);
  EXPECT_EQ(s.code(), StatusCode::kUnsupportedEncoding);
  EXPECT_NE(s.message().find("too large"), std::string::npos) << s.message();
  // A caller's own limit.
  EXPECT_EQ(DecodeJpeg(jpeg, ChannelOrder::kRgb, &img, 255).code(),
            StatusCode::kUnsupportedEncoding);
  EXPECT_TRUE(DecodeJpeg(jpeg, ChannelOrder::kRgb, &img, 256).ok());
  // Zero height (a DNL-style stream): refused by libjpeg, as a status.
  Bytes zero = jpeg;
  zero[sof + 5] = 0;
  zero[sof + 6] = 0;
  EXPECT_EQ(DecodeJpeg(zero, ChannelOrder::kRgb, &img).code(), StatusCode::kUnsupportedEncoding);
}

// The visual memory end to end against its pipeline before the codec (resize INTER_AREA,
// RGB -> BGR, imencode at the configured quality; imdecode, BGR -> RGB): the same number of
// stored bytes and the same decoded pixels the learned selector sees.
TEST(JpegCodec, VisualMemoryFramesAreWhatOpenCvMade) {
  for (int quality : {60, 85, 95}) {
    candidates::VisualMemoryOptions options;
    options.jpeg_quality = quality;
    candidates::VisualMemory memory(options);
    const cv::Mat frame = Analytic(480, 640, 77u + quality);  // the simulator's frame size
    ASSERT_TRUE(memory.RememberFrontier(1.0, 2.0, frame, 0.0).ok());
    ASSERT_TRUE(memory.RememberTarget(Analytic(113, 151, 5), 0.0).ok());  // under stored_width
    cv::Mat small;
    cv::resize(frame, small, cv::Size(224, 168), 0, 0, cv::INTER_AREA);
    const Bytes peer_frontier = OpenCvJpeg(ToBgr(small), quality);
    const Bytes peer_target = OpenCvJpeg(ToBgr(Analytic(113, 151, 5)), quality);
    EXPECT_EQ(memory.bytes(), peer_frontier.size() + peer_target.size());
    cv::Mat ours;
    ASSERT_TRUE(memory.FrontierImage(1.0, 2.0, &ours).ok());
    EXPECT_TRUE(SamePixels(ours, ToBgr(cv::imdecode(peer_frontier, cv::IMREAD_COLOR))));
    ASSERT_TRUE(memory.TargetImage(&ours).ok());
    EXPECT_TRUE(SamePixels(ours, ToBgr(cv::imdecode(peer_target, cv::IMREAD_COLOR))));
  }
}

// ---- PNG

Bytes OpenCvPng(const cv::Mat& bgr) {
  std::vector<uchar> out;
  EXPECT_TRUE(cv::imencode(".png", bgr, out));
  return Bytes(out.begin(), out.end());
}

TEST(PngCodec, BytesEqualOpenCvImencodeAndPixelsRoundTripExactly) {
  for (const cv::Size& size : kSizes) {
    SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height));
    const cv::Mat rgb = Analytic(size.height, size.width, 3u * size.width + size.height);
    const cv::Mat bgr = ToBgr(rgb);
    Bytes from_rgb, from_bgr;
    ASSERT_TRUE(EncodePng(rgb, ChannelOrder::kRgb, &from_rgb).ok());
    ASSERT_TRUE(EncodePng(bgr, ChannelOrder::kBgr, &from_bgr).ok());
    EXPECT_EQ(from_rgb, OpenCvPng(bgr));
    EXPECT_EQ(from_bgr, from_rgb);
    EXPECT_TRUE(SamePixels(cv::imdecode(from_rgb, cv::IMREAD_COLOR), bgr));
  }
  const cv::Mat frame = Analytic(100, 90, 1);
  const cv::Mat view = frame(cv::Rect(3, 4, 51, 33));
  Bytes ours;
  ASSERT_TRUE(EncodePng(view, ChannelOrder::kRgb, &ours).ok());
  EXPECT_EQ(ours, OpenCvPng(ToBgr(view)));
}

TEST(PngCodec, FileEqualsOpenCvImwrite) {
  const cv::Mat rgb = Analytic(448, 448, 12);
  const std::string ours = testing::TempDir() + "intentnav_codec_ours.png";
  const std::string peer = testing::TempDir() + "intentnav_codec_opencv.png";
  ASSERT_TRUE(WritePngFile(rgb, ChannelOrder::kRgb, ours).ok());
  ASSERT_TRUE(cv::imwrite(peer, ToBgr(rgb)));
  auto read = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  const Bytes a = read(ours);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, read(peer));
  std::remove(ours.c_str());
  std::remove(peer.c_str());
}

TEST(PngCodec, BadArgumentsAndUnwritablePaths) {
  Bytes out;
  EXPECT_EQ(EncodePng(Analytic(4, 4, 1), ChannelOrder::kRgb, nullptr).code(),
            StatusCode::kNullArgument);
  EXPECT_EQ(EncodePng(cv::Mat(), ChannelOrder::kRgb, &out).code(),
            StatusCode::kUnsupportedEncoding);
  EXPECT_EQ(EncodePng(cv::Mat(4, 4, CV_8UC4), ChannelOrder::kRgb, &out).code(),
            StatusCode::kUnsupportedEncoding);
  EXPECT_EQ(WritePngFile(Analytic(4, 4, 1), ChannelOrder::kRgb, "/nonexistent-dir/x.png").code(),
            StatusCode::kIo);
  EXPECT_EQ(WritePngFile(Analytic(4, 4, 1), ChannelOrder::kRgb, testing::TempDir()).code(),
            StatusCode::kIo);  // a directory
  EXPECT_EQ(WritePngFile(cv::Mat(), ChannelOrder::kRgb, "/tmp/never.png").code(),
            StatusCode::kUnsupportedEncoding);
}

}  // namespace
}  // namespace intentnav::codec
