// auv-homing.yaml's `threads:`: each service thread's scheduling, mlockall, require_rt.
#include "config/service/section_readers.hpp"

namespace ssl::config::service_sections {

yaml::Fail readThreads(const yaml::Section& root, ThreadsSection* out) {
  yaml::Section s;
  if (auto f = root.open("threads",
                         {"lock_memory", "require_rt", "vision", "vision_helper", "tracker",
                          "control", "can", "telemetry"},
                         &s)) {
    return f;
  }
  if (auto f = s.boolean("lock_memory", &out->lock_memory)) return f;
  if (auto f = s.boolean("require_rt", &out->require_rt)) return f;
  for (auv_homing::ThreadPolicy* p : {&out->vision, &out->vision_helper, &out->tracker,
                                      &out->control, &out->can, &out->telemetry}) {
    if (!s.has(p->name)) continue;
    yaml::Section m;
    if (auto f = s.open(p->name, {"sched", "priority", "cpu"}, &m)) return f;
    if (auto f = m.choice<auv_homing::SchedPolicy>(
            "sched",
            {{"other", auv_homing::SchedPolicy::kOther}, {"fifo", auv_homing::SchedPolicy::kFifo}},
            &p->sched)) {
      return f;
    }
    if (p->sched == auv_homing::SchedPolicy::kFifo) {
      if (!m.has("priority")) {
        return yaml::Failure{m.line(),
                             m.field("priority") + ": missing required field (sched: fifo)"};
      }
      if (auto f = m.integer("priority", 1, 99, &p->priority)) return f;
    } else {
      if (auto f = m.integer("priority", 0, 0, &p->priority)) return f;
    }
    if (auto f = m.integer("cpu", -1, 1023, &p->cpu)) return f;
  }
  return std::nullopt;
}

}  // namespace ssl::config::service_sections
