// nodeIdentity: what our DroneCAN node says it is (GetNodeInfo): the build and the machine.
#pragma once

#include <string>

#include "node_services.hpp"

namespace ssl::auv_homing {

// `version` "MAJOR.MINOR[.PATCH]", `vcs_commit` the build's git commit in hex ("" when the
// tree was not a git checkout), `machine_id_path` a systemd machine-id file (32 hex digits,
// 128 bits: the hardware unique id; unreadable or malformed: zeros, which the specification
// reads as "unknown").
NodeIdentity nodeIdentity(const std::string& version, const std::string& vcs_commit,
                          const std::string& machine_id_path = "/etc/machine-id");

}  // namespace ssl::auv_homing
