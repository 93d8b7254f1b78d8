// Vendor selection and the participant factory.
//
// Each backend is a plugin, lib/kairos/libkairos-dds-<vendor>.so, loaded with
// dlopen the first time a participant of that vendor is made (the ROS 2 rmw
// pattern). A process therefore maps only the middleware it uses
// (bench/FINDINGS.md F3).
//
// Plugin directory, first match: $KAIROS_DDS_PLUGIN_DIR, then relative to the
// running executable: <exe dir>/KAIROS_DDS_PLUGIN_RELDIR (the installed layout,
// bin -> lib/kairos, set by cmake/KairosInstall.cmake) and <exe dir>/../lib/kairos
// (the build tree: build/bin, build/lib/kairos). No absolute path is compiled in,
// so a build tree or an install prefix can be moved.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <mutex>

#include "kairos/dds/backend.hpp"
#include "kairos/dds/dds.hpp"

#ifndef KAIROS_DDS_PLUGIN_RELDIR
#define KAIROS_DDS_PLUGIN_RELDIR "../lib/kairos"
#endif

namespace kairos::dds {
namespace {

const char* plugin_stem(Vendor v) { return v == Vendor::Cyclone ? "cyclone" : "fastdds"; }

std::string exe_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  std::string p(buf, static_cast<std::size_t>(n));
  const auto slash = p.rfind('/');
  return slash == std::string::npos ? std::string() : p.substr(0, slash);
}

std::vector<std::string> plugin_dirs() {
  std::vector<std::string> dirs;
  if (const char* e = std::getenv("KAIROS_DDS_PLUGIN_DIR"); e != nullptr && *e != '\0') dirs.emplace_back(e);
  const std::string ed = exe_dir();
  if (!ed.empty()) {
    dirs.push_back(ed + "/" KAIROS_DDS_PLUGIN_RELDIR);
    if (dirs.back() != ed + "/../lib/kairos") dirs.push_back(ed + "/../lib/kairos");
  }
  return dirs;
}

// Path of the vendor's plugin, "" when none of the directories has it.
std::string plugin_path(Vendor v) {
  for (const std::string& d : plugin_dirs()) {
    const std::string p = d + "/" + kPluginPrefix + plugin_stem(v) + ".so";
    if (access(p.c_str(), R_OK) == 0) return p;
  }
  return "";
}

struct Loaded {
  std::once_flag once;
  MakeParticipantFn make = nullptr;
  std::string error;
};
Loaded g_loaded[2];

// Loads the plugin once per process and keeps it loaded (no dlclose: the
// middleware's own threads and atexit handlers live in it).
MakeParticipantFn load(Vendor v) {
  Loaded& l = g_loaded[v == Vendor::Cyclone ? 0 : 1];
  std::call_once(l.once, [&] {
    const std::string path = plugin_path(v);
    if (path.empty()) {
      std::string where;
      for (const std::string& d : plugin_dirs()) where += (where.empty() ? "" : ", ") + d;
      l.error = std::string("DDS vendor '") + to_string(v) + "': plugin " + kPluginPrefix + plugin_stem(v) +
                ".so not found in " + where + " (rebuild, or set KAIROS_DDS_PLUGIN_DIR)";
      return;
    }
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (h == nullptr) {
      const char* e = dlerror();
      l.error = std::string("DDS vendor '") + to_string(v) + "': cannot load " + path + ": " + (e ? e : "?") +
                " (is the vendor's Debian package installed? scripts/setup-deps.sh)";
      return;
    }
    void* abi = dlsym(h, kPluginAbiSymbol);
    if (abi == nullptr || *static_cast<const int*>(abi) != kPluginAbi) {
      l.error = path + " was built for another kairos DDS interface (rebuild the project)";
      return;
    }
    l.make = reinterpret_cast<MakeParticipantFn>(dlsym(h, kPluginFactorySymbol));
    if (l.make == nullptr) l.error = path + " has no " + kPluginFactorySymbol + " (rebuild the project)";
  });
  if (l.make == nullptr) throw Error(l.error);
  return l.make;
}

std::string available_list() {
  std::string s;
  for (Vendor v : available_vendors()) s += (s.empty() ? "" : ", ") + std::string(to_string(v));
  return s.empty() ? std::string("none") : s;
}

}  // namespace

std::vector<Vendor> available_vendors() {
  std::vector<Vendor> v;
  for (Vendor x : {Vendor::Cyclone, Vendor::FastDds})
    if (!plugin_path(x).empty()) v.push_back(x);
  return v;
}

Vendor resolve_vendor(const std::string& cli_value) {
  std::string name = cli_value;
  if (name.empty()) {
    const char* env = std::getenv("KAIROS_DDS");
    if (env != nullptr && *env != '\0') name = env;
  }
  if (name.empty()) name = "cyclone";
  const auto v = parse_vendor(name);
  if (!v) throw Error("unknown DDS vendor '" + name + "': available: " + available_list() + " (use --dds or KAIROS_DDS)");
  for (Vendor a : available_vendors())
    if (a == *v) return *v;
  throw Error("DDS vendor '" + name + "' is not built in: available: " + available_list() +
              " (use --dds or KAIROS_DDS)");
}

std::unique_ptr<Participant> make_participant(Vendor vendor, int domain_id, const ParticipantOptions& options) {
  validate_domain_id(domain_id);
  return std::unique_ptr<Participant>(load(vendor)(domain_id, options));
}

}  // namespace kairos::dds
