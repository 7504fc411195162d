// Settings of each frame source, as parsed from a device URI (hw/camera/camera_uri.hpp) or
// filled in by code. A zero means "leave the driver's value" unless stated otherwise.
#pragma once

#include <string>

namespace saccade::hw::camera {

/// OpenCV VideoCapture on V4L2 (`v4l2:/dev/video0?width=640&height=480&fps=30&fourcc=MJPG`).
struct V4l2Config {
  std::string device;     ///< device node, e.g. /dev/video0
  int width = 0;          ///< px (0: driver default)
  int height = 0;         ///< px (0: driver default)
  double fps = 0.0;       ///< frames/s (0: driver default)
  std::string fourcc;     ///< four characters, e.g. MJPG or YUYV (empty: driver default)
  int buffers = 0;        ///< driver buffer count, CAP_PROP_BUFFERSIZE (0: OpenCV default)
};

/// A GenICam camera through Aravis 0.8
/// (`aravis:Fake_1?width=512&height=512&fps=500&exposure_us=1000`).
struct AravisConfig {
  std::string device_id;  ///< Aravis device id (e.g. "Fake_1", or vendor-model-serial)
  int x = 0, y = 0;       ///< region offset, px
  int width = 0;          ///< region width, px (0: camera default)
  int height = 0;         ///< region height, px (0: camera default)
  double fps = 0.0;       ///< AcquisitionFrameRate, frames/s (0: camera default)
  double exposure_s = 0.0;  ///< ExposureTime, s (0: camera default); URI key exposure_us
  std::string pixel_format; ///< GenICam name: Mono8, Mono16, BayerRG8, ... (empty: camera default)
  int buffers = 8;        ///< buffers in the preallocated pool (>= 2)
};

/// What a file source plays.
enum class FileKind {
  kVideo,   ///< a video file decoded by OpenCV (FFmpeg / GStreamer)
  kImages,  ///< every image in a directory, in lexicographic order of the file names
};

/// Pixel layout a file source delivers.
enum class FileColor { kBgr, kGray };

/// A video file (`file:clip.avi?fps=30&loop=1`) or an image sequence
/// (`images:DIR?fps=30&color=gray`) played as a camera, paced by the injected clock.
struct FileSourceConfig {
  FileKind kind = FileKind::kVideo;
  std::string path;       ///< file (kVideo) or directory (kImages)
  double fps = 0.0;       ///< pacing rate, frames/s (0 for a video: the container's rate; required for images)
  bool loop = false;      ///< start again at the end (otherwise read() reports the end)
  FileColor color = FileColor::kBgr;
  int width = 0;          ///< resize to this width, px (0: as stored)
  int height = 0;         ///< resize to this height, px (0: as stored)
  int lookahead = 4;      ///< decoded frames buffered ahead of the reader (>= 1)
};

/// A camera of the simulated world rendered live (`sim:cam1`; hw/sim/sim_frame_source.hpp).
/// Frame rate, exposure and sensor are the world's camera settings (its `world:` config).
struct SimSourceConfig {
  std::string camera;     ///< the camera's name in the SimulatedWorld
};

}  // namespace saccade::hw::camera
