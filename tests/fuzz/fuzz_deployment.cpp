// Fuzz target: the deployment file loader (common/service deployment.cpp, with the transport
// section, the realtime sections and, through services.sim.params, the parameter loader).
// Input: the file's text, written to a scratch file (load_deployment takes a path) in a scratch
// deploy/ folder beside a link to the repository's sim/, so the seeds' (deploy/*.yaml) relative
// params paths resolve as beside the real files.
// Documented errors: service::ConfigError, transport::ConfigError, ParamsError. A file that
// loads is queried like `hdrive launch` does (services per host, each service's transport).
#include <unistd.h>

#include <filesystem>

#include "fuzz_support.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/service/config_section.h"
#include "hdrive/service/deployment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = [] {
    const std::filesystem::path root = "/dev/shm/hdrive-fuzz-deployment-" + std::to_string(getpid());
    std::filesystem::create_directories(root / "deploy");
    if (!std::filesystem::exists(root / "sim")) std::filesystem::create_directory_symlink(HDRIVE_SOURCE_DIR "/sim", root / "sim");
    return (root / "deploy" / "input.yaml").string();
  }();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) hdrive::fuzz::finding("cannot write " + path);
  }
  using namespace hdrive::service;
  DeploymentConfig d;
  try {
    d = load_deployment(path);
  } catch (const ConfigError&) {
    return 0;
  } catch (const hdrive::transport::ConfigError&) {
    return 0;
  } catch (const hdrive::ParamsError&) {
    return 0;
  }
  std::size_t placed = 0;
  if (d.hosts.empty()) {
    placed = services_on(d, "").size();
  } else {
    for (const HostSettings& h : d.hosts) {
      placed += services_on(d, h.name).size();
      (void)shm_on_host(d, h.name);
    }
  }
  if (placed != d.services.size()) hdrive::fuzz::finding("services_on does not place every service exactly once");
  for (const std::string& s : d.services) {
    const hdrive::transport::TransportConfig t = transport_for(d, s);
    try {
      hdrive::transport::validate(t, "transport_for(" + s + ")");
    } catch (const hdrive::transport::ConfigError& e) {
      hdrive::fuzz::finding(std::string("a loaded file gives an invalid transport: ") + e.what());
    }
  }
  return 0;
}
