// DDS-Security for a run (docs/security.md): the files Fast DDS's builtin
// plugins need (PKI-DH authentication, Access-Permissions access control,
// AES-GCM-GMAC crypto), made with OpenSSL, and the participant properties
// that load them.
//
// A key folder holds, for every process identity NAME ("plant", "leader",
// "monitor", "agent-<g>"):
//   ca.cert.pem               the run's CA (identity and permissions CA)
//   governance.p7s            signed: who may join, what is protected
//   NAME.cert.pem             NAME's identity certificate, CN=NAME
//   NAME.key.pem              its private key (mode 0600)
//   NAME.permissions.p7s      signed: the topics NAME may publish and read
// The folder is mode 0700 and every file 0600. A CA made for the folder has
// its private key thrown away once everything is signed: nobody can add an
// identity to a run's folder afterwards. A user's own CA (CaSource) signs
// instead and its key stays where it is.
#ifndef SWARM_DDS_SECURITY_H_
#define SWARM_DDS_SECURITY_H_

#include <cstdint>
#include <string>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace swarm {
namespace dds {
namespace security {

// What the governance protects the payloads and submessages with.
enum class Protection { kEncrypt, kSign };
Protection ParseProtection(const std::string& opt, const std::string& text);  // "encrypt" | "sign"
const char* ProtectionName(Protection p);

// One process's permissions: the topic names (or fnmatch patterns) it may
// publish and subscribe to. Everything else is denied.
struct Grant {
  std::string identity;
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

struct KeySpec {
  std::vector<Grant> grants;
  // The domain ids the grants hold for: [domain_min, domain_max].
  uint32_t domain_min = 0;
  uint32_t domain_max = 232;
  // The partition (fnmatch pattern) every grant is restricted to, e.g. a
  // run's "swarm.run.<id>" or "swarm.run.*".
  std::string partition = "swarm.run.*";
  Protection protection = Protection::kEncrypt;
  // Certificates and permissions are valid from a day ago (time zones:
  // docs/security.md) to this many days from now.
  uint32_t valid_days = 30;
  // Organisation in every subject name, e.g. "swarm run <id>".
  std::string organisation = "swarm";
  // A user's CA: PEM certificate and unencrypted PEM private key (both or
  // neither). Empty: a new CA (EC P-256) is made and its key discarded.
  std::string ca_cert_file;
  std::string ca_key_file;
};

// Creates folder `dir` (it must not exist) with the files above. Written
// into a temporary sibling and renamed at the end: on any failure nothing is
// left. Throws std::invalid_argument for bad input (a grant without an
// identity, a name that is not [A-Za-z0-9._-]+, an unreadable or mismatched
// CA, `dir` exists), std::runtime_error if OpenSSL or the file system fail.
void WriteKeyFolder(const std::string& dir, const KeySpec& spec);

// The properties that make a participant use identity `identity` of key
// folder `dir`. Checks first that every file is there and readable and that
// the private key is not readable by group or others (std::invalid_argument
// naming the file otherwise).
void AddSecurityProperties(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& dir,
                           const std::string& identity);

// The subject name of identity `identity`'s certificate and grant.
std::string SubjectName(const std::string& identity, const std::string& organisation);

// The files of key folder `dir` that identity `identity` uses.
std::vector<std::string> FolderFiles(const std::string& identity);

// The governance and permissions XML (unsigned), for tests and docs.
std::string GovernanceXml(const KeySpec& spec);
std::string PermissionsXml(const KeySpec& spec, const Grant& grant, const std::string& subject,
                           const std::string& not_before, const std::string& not_after);

}  // namespace security
}  // namespace dds
}  // namespace swarm

#endif  // SWARM_DDS_SECURITY_H_
