// Reads counters only (after the run, on the thread that ran it).
#include "hw/run/link_figures.hpp"

#include "hw/devsim/devsim_pan_tilt.hpp"
#include "hw/pan_tilt_loop_device.hpp"
#include "hw/ptu/ptu_device.hpp"
#include "hw/visca/visca_pan_tilt.hpp"

namespace saccade::hw {

nlohmann::json link_figures(const std::vector<LoopDevice*>& devices) {
  nlohmann::json out = nlohmann::json::object();
  for (LoopDevice* dev : devices) {
    auto* unit = dynamic_cast<PanTiltLoopDevice*>(dev);
    if (!unit) continue;
    PanTiltDevice* driver = &unit->unit();
    auto* devsim = dynamic_cast<devsim::DevsimPanTilt*>(driver);
    if (devsim) driver = &devsim->driver();
    if (auto* visca = dynamic_cast<visca::ViscaPanTilt*>(driver)) {
      // The camera's one link (its lens, if bound, shares it: hw/visca/visca_uri.hpp).
      const visca::ViscaCounters& c = visca->link().counters();
      out[dev->name()] = {{"driver",
                           {{"timeouts", c.timeouts},
                            {"garbage", c.garbage},
                            {"stale", c.stale},
                            {"rejected", c.rejected},
                            {"buffer_full", c.buffer_full},
                            {"cancels", c.cancels},
                            {"resyncs", c.resyncs},
                            {"reconnects", c.reconnects}}}};
      continue;
    }
    const auto* ptu = dynamic_cast<const ptu::PtuDevice*>(driver);
    if (!ptu) continue;
    const ptu::PtuCounters& c = ptu->counters();
    nlohmann::json figures = {{"driver",
                               {{"timeouts", c.timeouts},
                                {"noise_lines", c.noise_lines},
                                {"bad_replies", c.bad_replies},
                                {"rejected", c.rejected},
                                {"resyncs", c.resyncs},
                                {"reconnects", c.reconnects}}}};
    if (devsim && devsim->has_pty_simulator()) {
      const devsim::InjectedFaults f = devsim->simulator().injected();
      figures["injected"] = {{"drops", f.drops}, {"corrupts", f.corrupts}, {"disconnects", f.disconnects}, {"reconnects", f.reconnects}};
    }
    out[dev->name()] = std::move(figures);
  }
  return out;
}

}  // namespace saccade::hw
