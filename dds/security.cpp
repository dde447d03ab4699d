// SPDX-License-Identifier: Apache-2.0
// The DDS Security settings of a participant (security.h) and the
// participant of an endpoint, secure when it names a security directory
// (dds_internal.h).
#include "dds/security.h"

#include <dds/dds.h>
#include <dds/security/dds_security_api_defs.h>

#include <filesystem>
#include <fstream>

#include "dds/dds_internal.h"

namespace semap::dds {
namespace {

namespace fs = std::filesystem;

// A plain file name: no directory part, nothing a shell or a URI reads.
bool IsPlainName(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                    (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

// The absolute path of dir/file; throws kFileNotFound unless it is a
// regular file that can be opened.
std::string Require(const fs::path& dir, const std::string& file) {
  const fs::path path = fs::absolute(dir / file).lexically_normal();
  std::error_code ec;
  const bool regular = fs::is_regular_file(path, ec);
  if (!regular || !std::ifstream(path)) {
    throw Error(ErrorCode::kFileNotFound, "security",
                "cannot read " + path.string() +
                    " (scripts/make-security.sh makes a security directory)");
  }
  return path.string();
}

std::string FileUri(const std::string& path) { return "file:" + path; }

}  // namespace

SecurityFiles FindSecurityFiles(const std::string& dir, const std::string& name) {
  if (!IsPlainName(name)) {
    throw Error(ErrorCode::kBadValue, "security",
                "identity \"" + name +
                    "\" is not a plain name (letters, digits, _ - .); give "
                    "--identity NAME for DIR/NAME_cert.pem");
  }
  const fs::path d(dir);
  SecurityFiles f;
  f.identity_ca = Require(d, "identity_ca.pem");
  f.permissions_ca = Require(d, "permissions_ca.pem");
  f.governance = Require(d, "governance.p7s");
  f.certificate = Require(d, name + "_cert.pem");
  f.private_key = Require(d, name + "_key.pem");
  f.permissions = Require(d, name + "_permissions.p7s");
  return f;
}

void SetSecurity(dds_qos* qos, const Endpoint& endpoint) {
  if (endpoint.security_dir.empty()) return;
  const SecurityFiles f =
      FindSecurityFiles(endpoint.security_dir, endpoint.identity);
  auto set = [qos](const char* name, const std::string& value) {
    dds_qset_prop(qos, name, value.c_str());
  };
  // The built-in plugins, by library name (Cyclone finds them on its plugin
  // path) and their entry points.
  set(DDS_SEC_PROP_AUTH_LIBRARY_PATH, "dds_security_auth");
  set(DDS_SEC_PROP_AUTH_LIBRARY_INIT, "init_authentication");
  set(DDS_SEC_PROP_AUTH_LIBRARY_FINALIZE, "finalize_authentication");
  set(DDS_SEC_PROP_CRYPTO_LIBRARY_PATH, "dds_security_crypto");
  set(DDS_SEC_PROP_CRYPTO_LIBRARY_INIT, "init_crypto");
  set(DDS_SEC_PROP_CRYPTO_LIBRARY_FINALIZE, "finalize_crypto");
  set(DDS_SEC_PROP_ACCESS_LIBRARY_PATH, "dds_security_ac");
  set(DDS_SEC_PROP_ACCESS_LIBRARY_INIT, "init_access_control");
  set(DDS_SEC_PROP_ACCESS_LIBRARY_FINALIZE, "finalize_access_control");
  // Who we are and what we may do.
  set(DDS_SEC_PROP_AUTH_IDENTITY_CA, FileUri(f.identity_ca));
  set(DDS_SEC_PROP_AUTH_IDENTITY_CERT, FileUri(f.certificate));
  set(DDS_SEC_PROP_AUTH_PRIV_KEY, FileUri(f.private_key));
  set(DDS_SEC_PROP_ACCESS_PERMISSIONS_CA, FileUri(f.permissions_ca));
  set(DDS_SEC_PROP_ACCESS_GOVERNANCE, FileUri(f.governance));
  set(DDS_SEC_PROP_ACCESS_PERMISSIONS, FileUri(f.permissions));
}

namespace internal {

Entity CreateParticipant(const Endpoint& endpoint) {
  if (endpoint.security_dir.empty()) {
    return Entity(dds_create_participant(endpoint.domain, nullptr, nullptr),
                  "dds_create_participant");
  }
  Qos qos;
  SetSecurity(qos.get(), endpoint);
  const dds_entity_t pp =
      dds_create_participant(endpoint.domain, qos.get(), nullptr);
  if (pp < 0) {
    throw Error(ErrorCode::kInvalidState, "dds",
                "dds_create_participant with DDS Security (identity " +
                    endpoint.identity + ", " + endpoint.security_dir +
                    ") failed: " + dds_strretcode(-pp) +
                    "; Cyclone's log names the reason");
  }
  return Entity(pp, "dds_create_participant");
}

}  // namespace internal
}  // namespace semap::dds
