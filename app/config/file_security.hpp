// File trust at start-up: the configuration and the files it names, writable by nobody else.
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

#include "base/result.hpp"

namespace ssl::config {

// Who the service trusts to have written its input files (sshd's StrictModes rule): a file
// must be owned by root or by the process's effective user, and writable by no one else.
struct FileTrust {
  uid_t euid = 0;  // the user the service runs as (geteuid())
  // Whether group `gid` is the private group of `owner` (its only member, as Debian's
  // user-private-group scheme makes it): a group-writable file in such a group is writable by
  // the owner alone, which a checkout under umask 002 gives. Unset: never.
  std::function<bool(gid_t gid, uid_t owner)> group_is_private;
};

// The trust of the process: geteuid() and groupIsPrivateTo() on the system's accounts.
FileTrust processFileTrust();

// True when every account whose primary group is `gid` is `owner`, the group lists no member
// but `owner`, and `owner` is in it (getpwent: start-up only, not thread-safe).
bool groupIsPrivateTo(gid_t gid, uid_t owner);

// Checks the file at `path` (symbolic links followed: the file read is the one that counts).
// Refuses, naming the file, what is wrong and the fix:
//   "PATH: owned by uid 1000 (alice), neither root nor the service's user (uid 0, root):
//    whoever owns it can change what the service does; fix: chown root PATH (or ...)"
//   "PATH: writable by others (mode 0666): anyone on this machine can change what the
//    service does; fix: chmod o-w PATH"
//   "PATH: writable by group G (mode 0664), which is not its owner's private group: its
//    members can change what the service does; fix: chmod g-w PATH"
// and "PATH: cannot check its permissions: <strerror>" when it cannot be stat'ed.
Status checkTrustedFile(const std::string& path, const FileTrust& trust);

// One input file of a configuration: the field that names it ("" for the configuration file
// itself) and its path.
struct InputFile {
  std::string field;
  std::string path;
};

// checkTrustedFile() on each; the first refusal, prefixed with its field ("camera.calibration:
// PATH: ...").
Status checkTrustedFiles(const std::vector<InputFile>& files, const FileTrust& trust);

}  // namespace ssl::config
