// DDS-Security for one participant (docs/deploy.md, "DDS-Security"): the
// files of one identity in a directory made by `./nr5g security init`, the
// dds.sec.* properties that turn the builtin plugins on, and a diagnosis
// naming the file Fast DDS refused.
#pragma once

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace nr5g::dds {

struct SecurityFiles {
  std::string identity;     // participant / certificate CN
  std::string ca;           // DIR/ca.pem: identity CA and permissions CA
  std::string governance;   // DIR/governance.p7s (S/MIME signed by the CA)
  std::string certificate;  // DIR/<identity>/cert.pem
  std::string private_key;  // DIR/<identity>/key.pem
  std::string permissions;  // DIR/<identity>/permissions.p7s (S/MIME signed by the CA)
};

/// The files of `identity` under `dir` (made absolute). Throws DdsError
/// naming the first file that is missing or unreadable.
SecurityFiles security_files(const std::string& dir, const std::string& identity);

/// Adds the dds.sec.* properties (PKI-DH, Access-Permissions, AES-GCM-GMAC)
/// for these files to `qos`.
void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files);

/// Why Fast DDS would refuse these files, checked with OpenSSL the way the
/// builtin plugins check them: "<file>: <reason>", or "" if every check
/// passes (the certificate chains to the CA and is valid now, the key is
/// the certificate's, governance and permissions verify against the CA,
/// the permissions name this certificate's subject and are valid now).
std::string diagnose_security(const SecurityFiles& files);

}  // namespace nr5g::dds
