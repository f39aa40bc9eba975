#pragma once
// DDS Security for hdrive participants (docs/security.md): the files of one identity, their
// start-up checks, and the governance and permissions documents `hdrive security init` signs.
// Who may publish what comes from kTopics' `writers` (topics.h): one table for code and docs.

#include <string>
#include <string_view>
#include <vector>

#include "hdrive/transport/topics.h"
#include "hdrive/transport/transport_config.h"

namespace hdrive::transport {

/// The files of one identity inside the folder `hdrive security init` writes (absolute paths):
/// DIR/{identity_ca.pem, permissions_ca.pem, governance.p7s}, DIR/<identity>/{cert.pem, key.pem,
/// permissions.p7s}.
struct SecurityFiles {
  std::string identity_ca;
  std::string permissions_ca;
  std::string governance;
  std::string certificate;
  std::string private_key;
  std::string permissions;
};

/// The files of `s.identity` in `s.dir`; throws TransportError when the identity is not set.
SecurityFiles security_files(const SecurityConfig& s);

/// What a participant checks before it hands the files to the middleware, which would fail with
/// no word of which file is wrong: each exists and is readable; the certificate verifies against
/// the identity CA (signed by it, within its validity); governance and permissions verify against
/// the permissions CA. Runs /usr/bin/openssl (at start-up only). Throws TransportError naming the
/// file and what is wrong with it.
void check_security_files(const SecurityFiles& f);

/// Runs argv (argv[0] a path, no shell) and returns its exit code (-1: could not run) with its
/// stdout and stderr in `output`.
int run_program(const std::vector<std::string>& argv, std::string* output);

/// Whether `identity` may publish `topic` (a service name, or a tool such as "operator"):
/// named in topic.writers, or topic.writers has "services" and `is_service`.
bool may_publish(std::string_view identity, bool is_service, const TopicInfo& topic);

/// The governance document (unsigned XML): domains 0..kMaxSecureDomain, no unauthenticated participants, join
/// access control, discovery, liveliness and RTPS messages protected (signed); every hdrive topic
/// with read and write access control; data encrypted when `encrypt`, otherwise signed only.
std::string governance_xml(bool encrypt);

/// The permissions document of one identity (unsigned XML): `subject_name` (RFC 2253, equal to
/// its certificate's subject), valid from `not_before` to `not_after` (YYYY-MM-DDTHH:MM:SS),
/// publishing only the topics may_publish grants, subscribing to every hdrive topic.
std::string permissions_xml(std::string_view identity, bool is_service, const std::string& subject_name,
                            const std::string& not_before, const std::string& not_after);

}  // namespace hdrive::transport
