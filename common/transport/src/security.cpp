// DDS Security files, checks and documents (security.h, docs/security.md).

#include "hdrive/transport/security.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hdrive/runtime/process.h"
#include "hdrive/transport/participant.h"

namespace hdrive::transport {

namespace {

constexpr const char* kOpenssl = "/usr/bin/openssl";

// A file the middleware will read: it exists, is a regular file and can be opened.
void check_readable(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw TransportError("DDS Security: " + std::string(what) + " " + path + " does not exist (hdrive security init writes it)");
  if (!std::filesystem::is_regular_file(path, ec)) throw TransportError("DDS Security: " + std::string(what) + " " + path + " is not a file");
  std::ifstream in(path);
  if (!in) throw TransportError("DDS Security: " + std::string(what) + " " + path + " is not readable: " + std::strerror(errno));
}

std::string first_line_of(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    out += (out.empty() ? "" : "; ") + line;
  }
  return out;
}

// Every hdrive topic ("hdrive/*" would also do; the list keeps the documents explicit).
void topic_list(std::ostringstream& x, std::string_view identity, bool is_service, bool publish) {
  x << "<topics>";
  for (const TopicInfo& t : kTopics) {
    if (!publish || may_publish(identity, is_service, t)) x << "<topic>" << t.name << "</topic>";
  }
  x << "</topics>";
}

// Every domain a secured participant may use (Cyclone's parser refuses ids above 230).
const std::string kDomains = "<domains><id_range><min>0</min><max>" + std::to_string(kMaxSecureDomain) + "</max></id_range></domains>";

}  // namespace

SecurityFiles security_files(const SecurityConfig& s) {
  if (s.identity.empty())
    throw TransportError("transport.security.identity is not set: services default to their name, tools name theirs "
                         "(--identity operator|viewer or HDRIVE_SECURITY_IDENTITY)");
  const std::filesystem::path dir = std::filesystem::absolute(s.dir);
  const std::filesystem::path id = dir / s.identity;
  return {(dir / "identity_ca.pem").string(), (dir / "permissions_ca.pem").string(), (dir / "governance.p7s").string(),
          (id / "cert.pem").string(),         (id / "key.pem").string(),            (id / "permissions.p7s").string()};
}

int run_program(const std::vector<std::string>& argv, std::string* output) {
  std::string out;
  try {
    const runtime::ExitStatus s = runtime::run(argv, &out);
    if (output != nullptr) *output = out;
    return s.exited ? s.code : -1;
  } catch (const std::runtime_error&) {
    return -1;
  }
}

void check_security_files(const SecurityFiles& f) {
  check_readable(f.identity_ca, "identity CA certificate");
  check_readable(f.permissions_ca, "permissions CA certificate");
  check_readable(f.governance, "governance document");
  check_readable(f.certificate, "identity certificate");
  check_readable(f.private_key, "private key");
  check_readable(f.permissions, "permissions document");
  std::string out;
  // -x509_strict: the checks Cyclone's and Fast DDS's own OpenSSL verification apply.
  const int rc = run_program({kOpenssl, "verify", "-x509_strict", "-CAfile", f.identity_ca, f.certificate}, &out);
  if (rc < 0 || rc == 127) throw TransportError("DDS Security: cannot run " + std::string(kOpenssl) + " to check " + f.certificate);
  if (rc != 0)
    throw TransportError("DDS Security: identity certificate " + f.certificate + " does not verify against the identity CA " +
                         f.identity_ca + ": openssl verify: " + first_line_of(out));
  for (const std::string* doc : {&f.governance, &f.permissions}) {
    const int r = run_program({kOpenssl, "smime", "-verify", "-in", *doc, "-CAfile", f.permissions_ca, "-out", "/dev/null"}, &out);
    if (r != 0)
      throw TransportError("DDS Security: " + *doc + " is not signed by the permissions CA " + f.permissions_ca +
                           ": openssl smime -verify: " + first_line_of(out));
  }
}

bool may_publish(std::string_view identity, bool is_service, const TopicInfo& topic) {
  std::string_view w = topic.writers;
  while (!w.empty()) {
    const std::size_t space = w.find(' ');
    const std::string_view name = w.substr(0, space);
    if (name == identity || (is_service && name == "services")) return true;
    if (space == std::string_view::npos) break;
    w.remove_prefix(space + 1);
  }
  return false;
}

std::string governance_xml(bool encrypt) {
  const char* protect = encrypt ? "ENCRYPT" : "SIGN";
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
       "<domain_access_rules><domain_rule>"
    << kDomains
    << "<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"
       "<enable_join_access_control>true</enable_join_access_control>"
       "<discovery_protection_kind>" << protect << "</discovery_protection_kind>"
       "<liveliness_protection_kind>" << protect << "</liveliness_protection_kind>"
       "<rtps_protection_kind>" << protect << "</rtps_protection_kind>"
       "<topic_access_rules><topic_rule><topic_expression>*</topic_expression>"
       "<enable_discovery_protection>true</enable_discovery_protection>"
       "<enable_liveliness_protection>true</enable_liveliness_protection>"
       "<enable_read_access_control>true</enable_read_access_control>"
       "<enable_write_access_control>true</enable_write_access_control>"
       "<metadata_protection_kind>" << protect << "</metadata_protection_kind>"
       "<data_protection_kind>" << (encrypt ? "ENCRYPT" : "NONE") << "</data_protection_kind>"
       "</topic_rule></topic_access_rules></domain_rule></domain_access_rules>\n</dds>\n";
  return x.str();
}

std::string permissions_xml(std::string_view identity, bool is_service, const std::string& subject_name,
                            const std::string& not_before, const std::string& not_after) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
       "<permissions><grant name=\"hdrive_"
    << identity << "\"><subject_name>" << subject_name << "</subject_name><validity><not_before>" << not_before
    << "</not_before><not_after>" << not_after << "</not_after></validity><allow_rule>" << kDomains;
  // Partitions: any (hdrive's transport.partition is a per-deployment choice).
  const char* partitions = "<partitions><partition>*</partition></partitions>";
  bool publishes = false;
  for (const TopicInfo& t : kTopics) publishes = publishes || may_publish(identity, is_service, t);
  if (publishes) {
    x << "<publish>";
    topic_list(x, identity, is_service, true);
    x << partitions << "</publish>";
  }
  x << "<subscribe>";
  topic_list(x, identity, is_service, false);
  x << partitions << "</subscribe></allow_rule><default>DENY</default></grant></permissions>\n</dds>\n";
  return x.str();
}

}  // namespace hdrive::transport
