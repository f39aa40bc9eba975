// hdrive security init: the lab's DDS Security files (docs/security.md) made with /usr/bin/openssl:
// an identity CA and a permissions CA, one EC key and signed certificate per service and tool,
// and the governance and per-identity permissions documents signed by the permissions CA. The
// documents come from hdrive/transport/security.h (who publishes what: kTopics' writers).

#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/service/deployment.h"
#include "hdrive/transport/security.h"
#include "subcommands.h"

namespace hdrive::tool {

namespace {

namespace fs = std::filesystem;
using transport::run_program;

constexpr const char* kOpenssl = "/usr/bin/openssl";

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool valid_name(const std::string& n) {
  if (n.empty()) return false;
  for (const char c : n) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  }
  return true;
}

// openssl with `args`; throws with its output when it fails.
std::string openssl(std::vector<std::string> args) {
  args.insert(args.begin(), kOpenssl);
  std::string out;
  const int rc = run_program(args, &out);
  if (rc != 0) {
    std::string line;
    for (const auto& a : args) line += (line.empty() ? "" : " ") + a;
    throw std::runtime_error(rc < 0 || rc == 127 ? "cannot run " + std::string(kOpenssl) + " (package openssl)"
                                                 : line + " failed (" + std::to_string(rc) + "): " + out);
  }
  return out;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

void new_key(const fs::path& key) {
  openssl({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out", key.string()});
}

std::string random_serial() {
  std::random_device rd;
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%08x%08x", rd() & 0x7fffffffu, rd());
  return buf;
}

void new_ca(const fs::path& key, const fs::path& cert, const std::string& cn, int days) {
  new_key(key);
  // Key usage: strict X.509 verification requires it; digitalSignature: the permissions CA signs S/MIME.
  openssl({"req", "-new", "-x509", "-key", key.string(), "-sha256", "-days", std::to_string(days), "-subj", "/CN=" + cn, "-set_serial",
           random_serial(), "-addext", "basicConstraints=critical,CA:TRUE", "-addext", "keyUsage=critical,keyCertSign,cRLSign,digitalSignature",
           "-out", cert.string()});
}

void new_identity(const fs::path& dir, const std::string& name, const fs::path& ca_cert, const fs::path& ca_key, int days) {
  const fs::path key = dir / "key.pem", csr = dir / "cert.csr", ext = dir / "cert.ext";
  new_key(key);
  openssl({"req", "-new", "-key", key.string(), "-subj", "/CN=" + name, "-out", csr.string()});
  write_text(ext, "basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n");
  openssl({"x509", "-req", "-in", csr.string(), "-CA", ca_cert.string(), "-CAkey", ca_key.string(), "-set_serial", random_serial(),
           "-days", std::to_string(days), "-sha256", "-extfile", ext.string(), "-out", (dir / "cert.pem").string()});
  fs::remove(csr);
  fs::remove(ext);
}

// The certificate's subject as the permissions document must name it (RFC 2253).
std::string subject_of(const fs::path& cert) {
  std::string s = openssl({"x509", "-in", cert.string(), "-noout", "-subject", "-nameopt", "RFC2253"});
  if (s.rfind("subject=", 0) == 0) s.erase(0, 8);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

void sign(const fs::path& xml, const fs::path& p7s, const fs::path& ca_cert, const fs::path& ca_key) {
  openssl({"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(), "-signer", ca_cert.string(), "-inkey", ca_key.string()});
}

std::string utc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

int init(int argc, const char* const* argv) {
  std::string dir_text, services_text, tools_text = "operator,viewer";
  bool encrypt = false, force = false;
  int days = 365;
  std::string all_services;
  for (const auto& s : service::known_services()) all_services += (all_services.empty() ? "" : ",") + s;
  services_text = all_services;
  cli::ArgParser p("hdrive security init",
                   "Creates the lab's DDS Security files: an identity CA, a permissions CA, a key and signed certificate per "
                   "service and tool, the governance and per-identity permissions documents signed by the permissions CA.");
  p.positional("DIR", &dir_text, "folder to write (transport.security.dir of the deployment)");
  p.option("services", &services_text, "LIST", "comma list of service identities (default " + all_services + ")");
  p.option("tools", &tools_text, "LIST", "comma list of tool identities (default operator,viewer; only operator may command)");
  p.flag("encrypt", &encrypt, "encrypt topic data and protocol messages (default: signed, not encrypted)");
  p.option("days", &days, "N", "validity of certificates and permissions in days (default 365)", 1, 36500);
  p.flag("force", &force, "replace existing keys, certificates and documents (every host then needs the new files)");
  p.epilog("Files: DIR/{identity_ca.pem,permissions_ca.pem,governance.p7s}, DIR/<identity>/{cert.pem,key.pem,permissions.p7s};\n"
           "the CA keys in DIR/ca/ (keep them off the lab hosts). docs/security.md.");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;

  std::vector<std::string> services = split_list(services_text), tools = split_list(tools_text);
  for (const auto& s : services) {
    bool known = false;
    for (const auto& k : service::known_services()) known = known || k == s;
    if (!known) {
      std::fprintf(stderr, "hdrive security init: --services: unknown service '%s' (known: %s)\n", s.c_str(), all_services.c_str());
      return 2;
    }
  }
  for (const auto& t : tools) {
    bool is_service = false;
    for (const auto& k : service::known_services()) is_service = is_service || k == t;
    if (!valid_name(t) || is_service || t == "ca") {
      std::fprintf(stderr, "hdrive security init: --tools: '%s' is not a tool name (letters, digits, '_', '-'; not a service or 'ca')\n",
                   t.c_str());
      return 2;
    }
  }

  const fs::path dir = fs::absolute(dir_text), ca = dir / "ca";
  const fs::path id_ca = dir / "identity_ca.pem", id_ca_key = ca / "identity_ca_key.pem";
  const fs::path perm_ca = dir / "permissions_ca.pem", perm_ca_key = ca / "permissions_ca_key.pem";
  struct Identity {
    std::string name;
    bool is_service;
  };
  std::vector<Identity> ids;
  for (const auto& s : services) ids.push_back({s, true});
  for (const auto& t : tools) ids.push_back({t, false});

  std::vector<fs::path> outputs{id_ca_key, id_ca, perm_ca_key, perm_ca, dir / "governance.xml", dir / "governance.p7s"};
  for (const auto& id : ids) {
    for (const char* f : {"key.pem", "cert.pem", "permissions.xml", "permissions.p7s"}) outputs.push_back(dir / id.name / f);
  }
  if (!force) {
    std::vector<fs::path> existing;
    for (const auto& f : outputs) {
      if (fs::exists(f)) existing.push_back(f);
    }
    if (!existing.empty()) {
      std::fprintf(stderr,
                   "hdrive security init: %s exists%s: refusing to overwrite keys, certificates and documents; "
                   "--force replaces them all (then every host needs the new files)\n",
                   existing.front().c_str(),
                   existing.size() > 1 ? (" (and " + std::to_string(existing.size() - 1) + " more files)").c_str() : "");
      return 1;
    }
  }

  ::umask(077);  // keys readable by their owner only; certificates and documents made 0644 below
  fs::create_directories(ca);
  new_ca(id_ca_key, id_ca, "hdrive identity CA", days);
  new_ca(perm_ca_key, perm_ca, "hdrive permissions CA", days);
  write_text(dir / "governance.xml", transport::governance_xml(encrypt));
  sign(dir / "governance.xml", dir / "governance.p7s", perm_ca, perm_ca_key);
  const auto now = std::chrono::system_clock::now();
  const std::string not_before = utc(now), not_after = utc(now + std::chrono::hours(24) * days);
  for (const auto& id : ids) {
    const fs::path d = dir / id.name;
    fs::create_directories(d);
    new_identity(d, id.name, id_ca, id_ca_key, days);
    write_text(d / "permissions.xml",
               transport::permissions_xml(id.name, id.is_service, subject_of(d / "cert.pem"), not_before, not_after));
    sign(d / "permissions.xml", d / "permissions.p7s", perm_ca, perm_ca_key);
    fs::permissions(d, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                           fs::perms::others_exec);
  }
  for (const auto& f : outputs) {
    if (f.filename() != "key.pem" && f.parent_path() != ca)
      fs::permissions(f, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
  }
  fs::permissions(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                           fs::perms::others_exec);

  std::printf("hdrive security init: wrote %s: identity CA, permissions CA, governance (topic data %s), %zu identities\n",
              dir.c_str(), encrypt ? "encrypted" : "signed, not encrypted", ids.size());
  std::printf("private keys (mode 0600; give each host only the keys of the identities it runs):\n");
  std::printf("  %-50s the identity CA's: signs certificates; keep it off the lab hosts\n", id_ca_key.c_str());
  std::printf("  %-50s the permissions CA's: signs governance and permissions; keep it off the lab hosts\n", perm_ca_key.c_str());
  for (const auto& id : ids) std::printf("  %-50s %s %s\n", (dir / id.name / "key.pem").c_str(), id.is_service ? "service" : "tool", id.name.c_str());
  std::printf("use: transport: {security: {dir: %s}} in the deployment (services use their own name; tools: --identity NAME "
              "--security-dir %s)\n",
              dir.c_str(), dir.c_str());
  std::printf("note: %s; a secured participant uses UDP only (no shared memory).\n", std::string(transport::kSecurityVendorReason).c_str());
  return 0;
}

}  // namespace

int security(int argc, const char* const* argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "init") return init(argc - 1, argv + 1);
  const bool help = what == "-h" || what == "--help";
  std::fprintf(help ? stdout : stderr, "usage: hdrive security init DIR [options]\n"
                                       "  init   the lab's CAs, identities, governance and permissions (docs/security.md)\n");
  if (!help && !what.empty()) std::fprintf(stderr, "hdrive security: unknown action '%s'\n", what.c_str());
  return help ? 0 : 2;
}

}  // namespace hdrive::tool
