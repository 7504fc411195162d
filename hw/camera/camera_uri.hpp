// Builds a frame source from a device URI, the form configs and `saccade run` use:
//
//   v4l2:/dev/video0?width=640&height=480&fps=30&fourcc=MJPG&buffers=2
//   aravis:Fake_1?x=0&y=0&width=512&height=512&fps=500&exposure_us=1000&pixel_format=Mono8&buffers=8
//   file:clip.avi?fps=30&loop=1&color=bgr|gray&width=&height=&lookahead=4
//   images:DIR?fps=30&loop=0&color=gray
//   sim:cam1                    camera "cam1" of the run's SimulatedWorld (no keys: its frame
//                               rate, exposure and sensor are the world's camera settings)
//
// Unknown keys are rejected (a misspelt key would otherwise silently run with the default).
// An Aravis id beginning with "Fake_" enables Aravis's Fake interface (test camera).
#pragma once

#include <memory>
#include <string_view>
#include <variant>

#include "hw/camera/frame_source.hpp"
#include "hw/camera/source_configs.hpp"

namespace saccade::hw::sim {
class SimulatedWorld;
}

namespace saccade::hw::camera {

/// The settings a URI asks for.
using CameraUriConfig = std::variant<V4l2Config, AravisConfig, FileSourceConfig, SimSourceConfig>;

/// Parses `uri`. @throws std::invalid_argument naming the URI and the offending scheme, key
/// or value.
CameraUriConfig parse_camera_uri(std::string_view uri);

/// An unconfigured source for `uri`, stamping frames on `clock` (which must outlive it).
/// Opening the device happens in configure(), whose Status names the device if it is
/// missing or unreachable (for `sim:`, a camera the world does not have).
/// @param world  the simulated world `sim:` cameras render (shared; unused by other schemes)
/// @throws std::invalid_argument on a malformed URI or a `sim:` URI without a world;
/// std::runtime_error for `aravis:` when saccade was built without Aravis.
std::unique_ptr<FrameSource> make_frame_source(std::string_view uri, const TimeSource& clock,
                                               std::string_view name = "camera",
                                               std::shared_ptr<const sim::SimulatedWorld> world = nullptr);

}  // namespace saccade::hw::camera
