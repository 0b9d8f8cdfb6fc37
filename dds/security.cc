#include "dds/security.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

namespace swarm {
namespace dds {
namespace security {
namespace {

namespace fs = std::filesystem;

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Ext = std::unique_ptr<X509_EXTENSION, Deleter<X509_EXTENSION, X509_EXTENSION_free>>;
using Bignum = std::unique_ptr<BIGNUM, Deleter<BIGNUM, BN_free>>;

// The last OpenSSL error, as text (and the queue cleared).
std::string OpenSslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "no OpenSSL error recorded";
  char text[256];
  ERR_error_string_n(code, text, sizeof(text));
  return text;
}

void CheckSsl(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("OpenSSL: " + what + ": " + OpenSslError());
}

bool IsName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// A subject DN value must not carry the characters that RFC 2253 escapes
// (Fast DDS compares subject names as RFC 2253 strings).
void CheckDnValue(const std::string& field, const std::string& value) {
  if (value.empty()) throw std::invalid_argument(field + " must not be empty");
  for (char c : value) {
    if (c == ',' || c == '+' || c == '"' || c == '\\' || c == '<' || c == '>' || c == ';' ||
        c == '=' || c == '/' || static_cast<unsigned char>(c) < 0x20) {
      throw std::invalid_argument(field + " must not contain ',+\"\\<>;=/' or control characters: '" +
                                  value + "'");
    }
  }
}

std::string UtcText(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

Key NewKey() {
  Key key(EVP_EC_gen("P-256"));
  CheckSsl(key != nullptr, "EC P-256 key generation");
  return key;
}

std::string ReadFile(const std::string& path, const std::string& what) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    throw std::invalid_argument(what + " cannot be read: '" + path + "': " + std::strerror(errno));
  }
  std::string data;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) data.append(buf, n);
  std::fclose(f);
  return data;
}

Bio MemBio(const std::string& data) {
  Bio bio(BIO_new_mem_buf(data.data(), static_cast<int>(data.size())));
  CheckSsl(bio != nullptr, "BIO_new_mem_buf");
  return bio;
}

std::string BioText(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

void AddName(X509_NAME* name, const char* field, const std::string& value) {
  CheckSsl(X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8,
                                      reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1,
                                      0) == 1,
           std::string("subject ") + field);
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  Ext ext(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value));
  CheckSsl(ext != nullptr, std::string("extension ") + value);
  CheckSsl(X509_add_ext(cert, ext.get(), -1) == 1, std::string("add extension ") + value);
}

// A certificate for `key` with subject CN=common_name,O=organisation, signed
// by (issuer, issuer_key), or self-signed when issuer is null (a CA).
Cert MakeCert(EVP_PKEY* key, const std::string& common_name, const std::string& organisation,
              X509* issuer, EVP_PKEY* issuer_key, std::time_t not_before, std::time_t not_after) {
  Cert cert(X509_new());
  CheckSsl(cert != nullptr, "X509_new");
  CheckSsl(X509_set_version(cert.get(), 2) == 1, "X509 version");
  unsigned char serial_bytes[16];
  CheckSsl(RAND_bytes(serial_bytes, sizeof(serial_bytes)) == 1, "serial number");
  serial_bytes[0] &= 0x7f;  // positive
  Bignum serial(BN_bin2bn(serial_bytes, sizeof(serial_bytes), nullptr));
  CheckSsl(serial != nullptr && BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(cert.get())) != nullptr,
           "serial number");
  CheckSsl(X509_time_adj_ex(X509_getm_notBefore(cert.get()), 0, 0, &not_before) != nullptr, "notBefore");
  CheckSsl(X509_time_adj_ex(X509_getm_notAfter(cert.get()), 0, 0, &not_after) != nullptr, "notAfter");
  CheckSsl(X509_set_pubkey(cert.get(), key) == 1, "public key");
  X509_NAME* name = X509_get_subject_name(cert.get());
  AddName(name, "CN", common_name);
  AddName(name, "O", organisation);
  const bool is_ca = issuer == nullptr;
  if (is_ca) {
    CheckSsl(X509_set_issuer_name(cert.get(), name) == 1, "issuer");
    AddExtension(cert.get(), cert.get(), NID_basic_constraints, "critical,CA:TRUE");
    AddExtension(cert.get(), cert.get(), NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
    AddExtension(cert.get(), cert.get(), NID_subject_key_identifier, "hash");
  } else {
    CheckSsl(X509_set_issuer_name(cert.get(), X509_get_subject_name(issuer)) == 1, "issuer");
    AddExtension(cert.get(), issuer, NID_basic_constraints, "critical,CA:FALSE");
    AddExtension(cert.get(), issuer, NID_key_usage, "critical,digitalSignature,keyAgreement");
    AddExtension(cert.get(), issuer, NID_subject_key_identifier, "hash");
    AddExtension(cert.get(), issuer, NID_authority_key_identifier, "keyid:always");
  }
  CheckSsl(X509_sign(cert.get(), is_ca ? key : issuer_key, EVP_sha256()) > 0, "certificate signature");
  return cert;
}

std::string CertPem(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  CheckSsl(out != nullptr && PEM_write_bio_X509(out.get(), cert) == 1, "PEM certificate");
  return BioText(out.get());
}

std::string KeyPem(EVP_PKEY* key) {
  Bio out(BIO_new(BIO_s_mem()));
  CheckSsl(out != nullptr &&
               PEM_write_bio_PrivateKey(out.get(), key, nullptr, nullptr, 0, nullptr, nullptr) == 1,
           "PEM private key");
  return BioText(out.get());
}

// `text` signed by the CA as S/MIME, detached, text mode: what
// `openssl smime -sign -text` writes and Fast DDS's access control reads.
std::string SignSmime(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in = MemBio(text);
  Pkcs7 p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  CheckSsl(p7 != nullptr, "PKCS7_sign");
  Bio out(BIO_new(BIO_s_mem()));
  CheckSsl(out != nullptr && SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) == 1,
           "SMIME_write_PKCS7");
  return BioText(out.get());
}

// Writes `data` to a new file (mode 0600; it must not exist).
void WriteNewFile(const fs::path& path, const std::string& data) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("Cannot create '" + path.string() + "': " + std::strerror(errno));
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error("Cannot write '" + path.string() + "': " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  // Mode exactly 0600, whatever the umask.
  if (::fchmod(fd, 0600) != 0 || ::fsync(fd) != 0 || ::close(fd) != 0) {
    throw std::runtime_error("Cannot finish '" + path.string() + "': " + std::strerror(errno));
  }
}

void CheckSpec(const KeySpec& spec) {
  if (spec.grants.empty()) throw std::invalid_argument("Key folder: no identities to make");
  std::set<std::string> seen;
  for (const Grant& g : spec.grants) {
    if (!IsName(g.identity)) {
      throw std::invalid_argument("Key folder: identity must be [A-Za-z0-9._-]+, got '" + g.identity + "'");
    }
    if (g.identity == "ca" || g.identity == "governance") {
      throw std::invalid_argument("Key folder: identity '" + g.identity + "' is reserved");
    }
    if (!seen.insert(g.identity).second) {
      throw std::invalid_argument("Key folder: identity '" + g.identity + "' given twice");
    }
    for (const auto* list : {&g.publish, &g.subscribe}) {
      for (const std::string& topic : *list) {
        if (topic.empty()) throw std::invalid_argument("Key folder: empty topic in the grant of " + g.identity);
      }
    }
  }
  if (spec.domain_min > spec.domain_max || spec.domain_max > 232) {
    throw std::invalid_argument("Key folder: domain range must be within 0..232, got " +
                                std::to_string(spec.domain_min) + ".." + std::to_string(spec.domain_max));
  }
  if (spec.partition.empty()) throw std::invalid_argument("Key folder: partition must not be empty");
  if (spec.valid_days == 0 || spec.valid_days > 3650) {
    throw std::invalid_argument("Key folder: validity must be 1..3650 days, got " +
                                std::to_string(spec.valid_days));
  }
  CheckDnValue("Key folder: organisation", spec.organisation);
  if (spec.ca_cert_file.empty() != spec.ca_key_file.empty()) {
    throw std::invalid_argument("Key folder: a CA needs both its certificate and its key file");
  }
}

std::string ProtectionKind(Protection p) { return p == Protection::kEncrypt ? "ENCRYPT" : "SIGN"; }

}  // namespace

Protection ParseProtection(const std::string& opt, const std::string& text) {
  if (text == "encrypt") return Protection::kEncrypt;
  if (text == "sign") return Protection::kSign;
  throw std::invalid_argument(opt + ": expected 'encrypt' or 'sign', got '" + text + "'");
}

const char* ProtectionName(Protection p) { return p == Protection::kEncrypt ? "encrypt" : "sign"; }

std::string SubjectName(const std::string& identity, const std::string& organisation) {
  // Fast DDS prints the certificate's subject with X509_NAME_print_ex(
  // XN_FLAG_RFC2253), which lists the entries last first, and compares piece
  // by piece, in order.
  return "O=" + organisation + ",CN=" + identity;
}

namespace {

constexpr const char* kXmlHead =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n";

// The <domains> block of governance and permissions: the run's domain range.
std::string DomainsXml(const KeySpec& spec, const std::string& indent) {
  return indent + "<domains>\n" + indent + "  <id_range><min>" + std::to_string(spec.domain_min) + "</min><max>" +
         std::to_string(spec.domain_max) + "</max></id_range>\n" + indent + "</domains>\n";
}

}  // namespace

std::string GovernanceXml(const KeySpec& spec) {
  const std::string kind = ProtectionKind(spec.protection);
  std::string x = kXmlHead;
  x += "  <domain_access_rules>\n";
  x += "    <domain_rule>\n";
  x += DomainsXml(spec, "      ");
  x += "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n";
  x += "      <enable_join_access_control>true</enable_join_access_control>\n";
  x += "      <discovery_protection_kind>" + kind + "</discovery_protection_kind>\n";
  x += "      <liveliness_protection_kind>" + kind + "</liveliness_protection_kind>\n";
  x += "      <rtps_protection_kind>NONE</rtps_protection_kind>\n";
  x += "      <topic_access_rules>\n";
  x += "        <topic_rule>\n";
  x += "          <topic_expression>*</topic_expression>\n";
  x += "          <enable_discovery_protection>true</enable_discovery_protection>\n";
  x += "          <enable_liveliness_protection>true</enable_liveliness_protection>\n";
  x += "          <enable_read_access_control>true</enable_read_access_control>\n";
  x += "          <enable_write_access_control>true</enable_write_access_control>\n";
  x += "          <metadata_protection_kind>" + kind + "</metadata_protection_kind>\n";
  // Payloads: ENCRYPT for encrypt. For sign, NONE: the submessage's SIGN
  // (metadata above) already covers the serialized payload inside the DATA
  // submessage, and Fast DDS 2.9's sign-only payload transform leaves the
  // CDR padding out of its GMAC, so receivers reject every padded sample
  // ("Error decoding encoded payload"; fixed upstream in 2026, eProsima/
  // Fast-DDS pull request 6498, not in Debian's 2.9.1).
  x += std::string("          <data_protection_kind>") +
       (spec.protection == Protection::kEncrypt ? "ENCRYPT" : "NONE") + "</data_protection_kind>\n";
  x += "        </topic_rule>\n";
  x += "      </topic_access_rules>\n";
  x += "    </domain_rule>\n";
  x += "  </domain_access_rules>\n";
  x += "</dds>\n";
  return x;
}

std::string PermissionsXml(const KeySpec& spec, const Grant& grant, const std::string& subject,
                           const std::string& not_before, const std::string& not_after) {
  auto criteria = [&](const char* tag, const std::vector<std::string>& topics) {
    std::string c = std::string("        <") + tag + ">\n          <topics>\n";
    for (const std::string& t : topics) c += "            <topic>" + XmlEscape(t) + "</topic>\n";
    c += "          </topics>\n          <partitions>\n            <partition>" +
         XmlEscape(spec.partition) + "</partition>\n          </partitions>\n        </" + tag + ">\n";
    return c;
  };
  std::string x = kXmlHead;
  x += "  <permissions>\n";
  x += "    <grant name=\"" + XmlEscape(grant.identity) + "\">\n";
  x += "      <subject_name>" + XmlEscape(subject) + "</subject_name>\n";
  x += "      <validity>\n";
  x += "        <not_before>" + not_before + "</not_before>\n";
  x += "        <not_after>" + not_after + "</not_after>\n";
  x += "      </validity>\n";
  x += "      <allow_rule>\n";
  x += DomainsXml(spec, "        ");
  if (!grant.publish.empty()) x += criteria("publish", grant.publish);
  if (!grant.subscribe.empty()) x += criteria("subscribe", grant.subscribe);
  x += "      </allow_rule>\n";
  x += "      <default>DENY</default>\n";
  x += "    </grant>\n";
  x += "  </permissions>\n";
  x += "</dds>\n";
  return x;
}

void WriteKeyFolder(const std::string& dir, const KeySpec& spec) {
  CheckSpec(spec);
  if (dir.empty()) throw std::invalid_argument("Key folder: no path given");
  const fs::path target = fs::absolute(fs::path(dir)).lexically_normal();
  std::error_code ec;
  if (fs::symlink_status(target, ec).type() != fs::file_type::not_found) {
    throw std::invalid_argument("Key folder '" + dir + "' exists already; choose a new path");
  }
  const fs::path parent = target.parent_path();
  if (!fs::is_directory(parent, ec)) {
    throw std::invalid_argument("Key folder '" + dir + "': its parent '" + parent.string() +
                                "' is not a directory");
  }

  // The CA: the user's, or a new one whose key lives only in this function.
  Key ca_key;
  Cert ca_cert;
  const std::time_t now = std::time(nullptr);
  // A day early: Fast DDS reads the permissions' dates as local time
  // (mktime), so a folder made on a host in one time zone and read in a
  // container in another must still be valid at once.
  const std::time_t not_before = now - 86400;
  const std::time_t not_after = now + static_cast<std::time_t>(spec.valid_days) * 86400;
  if (!spec.ca_cert_file.empty()) {
    const std::string cert_pem = ReadFile(spec.ca_cert_file, "CA certificate");
    const std::string key_pem = ReadFile(spec.ca_key_file, "CA key");
    Bio cert_bio = MemBio(cert_pem);
    ca_cert.reset(PEM_read_bio_X509(cert_bio.get(), nullptr, nullptr, nullptr));
    if (ca_cert == nullptr) {
      ERR_clear_error();
      throw std::invalid_argument("CA certificate '" + spec.ca_cert_file + "' is not a PEM certificate");
    }
    Bio key_bio = MemBio(key_pem);
    ca_key.reset(PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
    if (ca_key == nullptr) {
      ERR_clear_error();
      throw std::invalid_argument("CA key '" + spec.ca_key_file +
                                  "' is not an unencrypted PEM private key");
    }
    if (X509_check_private_key(ca_cert.get(), ca_key.get()) != 1) {
      ERR_clear_error();
      throw std::invalid_argument("CA key '" + spec.ca_key_file + "' does not belong to the certificate '" +
                                  spec.ca_cert_file + "'");
    }
    if (X509_check_ca(ca_cert.get()) == 0) {
      throw std::invalid_argument("CA certificate '" + spec.ca_cert_file + "' is not a CA certificate");
    }
  } else {
    ca_key = NewKey();
    ca_cert = MakeCert(ca_key.get(), "swarm CA", spec.organisation, nullptr, nullptr, not_before, not_after);
  }

  // Everything into a private temporary sibling, renamed at the end.
  std::string tmpl = (parent / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw std::runtime_error("Cannot create a temporary folder beside '" + dir + "': " + std::strerror(errno));
  }
  const fs::path tmp(tmpl);
  try {
    WriteNewFile(tmp / "ca.cert.pem", CertPem(ca_cert.get()));
    WriteNewFile(tmp / "governance.p7s", SignSmime(GovernanceXml(spec), ca_cert.get(), ca_key.get()));
    for (const Grant& g : spec.grants) {
      Key key = NewKey();
      Cert cert = MakeCert(key.get(), g.identity, spec.organisation, ca_cert.get(), ca_key.get(),
                           not_before, not_after);
      WriteNewFile(tmp / (g.identity + ".key.pem"), KeyPem(key.get()));
      WriteNewFile(tmp / (g.identity + ".cert.pem"), CertPem(cert.get()));
      const std::string permissions = PermissionsXml(spec, g, SubjectName(g.identity, spec.organisation),
                                                     UtcText(not_before), UtcText(not_after));
      WriteNewFile(tmp / (g.identity + ".permissions.p7s"), SignSmime(permissions, ca_cert.get(), ca_key.get()));
    }
    if (::chmod(tmp.c_str(), 0700) != 0) {
      throw std::runtime_error("Cannot set the mode of '" + tmp.string() + "': " + std::strerror(errno));
    }
    if (::rename(tmp.c_str(), target.c_str()) != 0) {
      throw std::runtime_error("Cannot rename '" + tmp.string() + "' to '" + target.string() +
                               "': " + std::strerror(errno));
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

std::vector<std::string> FolderFiles(const std::string& identity) {
  return {"ca.cert.pem", "governance.p7s", identity + ".cert.pem", identity + ".key.pem",
          identity + ".permissions.p7s"};
}

void AddSecurityProperties(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& dir,
                           const std::string& identity) {
  if (!IsName(identity)) {
    throw std::invalid_argument("DDS security identity must be [A-Za-z0-9._-]+, got '" + identity + "'");
  }
  const fs::path folder = fs::absolute(fs::path(dir)).lexically_normal();
  for (const std::string& name : FolderFiles(identity)) {
    const fs::path file = folder / name;
    if (::access(file.c_str(), R_OK) != 0) {
      throw std::invalid_argument("DDS security: '" + file.string() + "' cannot be read (" +
                                  std::strerror(errno) + "); is '" + dir +
                                  "' the key folder of this run (swarm keys) and '" + identity +
                                  "' one of its identities?");
    }
  }
  const fs::path key = folder / (identity + ".key.pem");
  struct stat st {};
  if (::stat(key.c_str(), &st) != 0 || (st.st_mode & 077) != 0) {
    throw std::invalid_argument("DDS security: private key '" + key.string() +
                                "' is readable by group or others; chmod 600 it");
  }
  // "file://" + an absolute path ("file:///abs/..."), as Fast DDS expects.
  auto file = [&](const std::string& name) { return "file://" + (folder / name).string(); };
  auto& props = qos.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) {
    props.emplace_back(name, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file("ca.cert.pem"));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(identity + ".cert.pem"));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file(identity + ".key.pem"));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("ca.cert.pem"));
  set("dds.sec.access.builtin.Access-Permissions.governance", file("governance.p7s"));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file(identity + ".permissions.p7s"));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace security
}  // namespace dds
}  // namespace swarm
