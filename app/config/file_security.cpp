// File trust at start-up: ownership and write permissions of the configuration's files.
#include "config/file_security.hpp"

#include <grp.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace ssl::config {
namespace {

std::string octal(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

std::string userName(uid_t uid) {
  std::vector<char> buffer(16384);
  passwd pw{};
  passwd* found = nullptr;
  if (getpwuid_r(uid, &pw, buffer.data(), buffer.size(), &found) == 0 && found != nullptr) {
    return found->pw_name;
  }
  return "no account";
}

std::string groupName(gid_t gid) {
  std::vector<char> buffer(16384);
  group gr{};
  group* found = nullptr;
  if (getgrgid_r(gid, &gr, buffer.data(), buffer.size(), &found) == 0 && found != nullptr) {
    return found->gr_name;
  }
  return std::to_string(gid);
}

}  // namespace

FileTrust processFileTrust() {
  FileTrust t;
  t.euid = geteuid();
  t.group_is_private = groupIsPrivateTo;
  return t;
}

bool groupIsPrivateTo(gid_t gid, uid_t owner) {
  std::vector<char> buffer(16384);
  group gr{};
  group* found = nullptr;
  if (getgrgid_r(gid, &gr, buffer.data(), buffer.size(), &found) != 0 || found == nullptr) {
    return false;  // an unknown group: who is in it cannot be known
  }
  const std::string owner_name = userName(owner);
  // Listed (supplementary) members: none, or only the owner.
  for (char** m = found->gr_mem; m != nullptr && *m != nullptr; ++m) {
    if (owner_name != *m) return false;
  }
  // Accounts whose primary group it is: only the owner, and the owner must be one of them.
  bool owner_in = false;
  bool other_in = false;
  setpwent();
  while (const passwd* pw = getpwent()) {
    if (pw->pw_gid != gid) continue;
    if (pw->pw_uid == owner) {
      owner_in = true;
    } else {
      other_in = true;
    }
  }
  endpwent();
  return owner_in && !other_in;
}

Status checkTrustedFile(const std::string& path, const FileTrust& trust) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return Error{path + ": cannot check its permissions: " + std::strerror(errno)};
  }
  if (st.st_uid != 0 && st.st_uid != trust.euid) {
    return Error{path + ": owned by uid " + std::to_string(st.st_uid) + " (" + userName(st.st_uid) +
                 "), neither root nor the service's user (uid " + std::to_string(trust.euid) +
                 ", " + userName(trust.euid) +
                 "): whoever owns it can change what the service does; fix: chown root " + path +
                 " (or chown it to the service's user)"};
  }
  if ((st.st_mode & S_IWOTH) != 0) {
    return Error{path + ": writable by others (mode " + octal(st.st_mode) +
                 "): anyone on this machine can change what the service does; fix: chmod o-w " +
                 path};
  }
  if ((st.st_mode & S_IWGRP) != 0 &&
      !(trust.group_is_private && trust.group_is_private(st.st_gid, st.st_uid))) {
    return Error{path + ": writable by group " + groupName(st.st_gid) + " (mode " +
                 octal(st.st_mode) +
                 "), which is not its owner's private group: its members can change what the "
                 "service does; fix: chmod g-w " +
                 path};
  }
  return {};
}

Status checkTrustedFiles(const std::vector<InputFile>& files, const FileTrust& trust) {
  for (const InputFile& f : files) {
    if (Status s = checkTrustedFile(f.path, trust); !s) {
      return f.field.empty() ? s : Status(s.error().withContext(f.field));
    }
  }
  return {};
}

}  // namespace ssl::config
