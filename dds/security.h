// SPDX-License-Identifier: Apache-2.0
// The DDS Security settings of a participant: from a security directory and
// an identity name, the files Cyclone's built-in plugins (authentication,
// access control, cryptography) read, and the participant QoS properties
// that load the plugins and name the files. Every file is checked before
// any DDS call, so a missing one is an Error naming it. Declares Cyclone's
// QoS type only (no DDS header).
#pragma once

#include <string>

#include "dds/topics.h"

struct dds_qos;  // Cyclone's dds_qos_t

namespace semap::dds {

/** The files of one identity in a security directory (absolute paths). */
struct SecurityFiles {
  std::string identity_ca;     // DIR/identity_ca.pem: CA of the certificates
  std::string permissions_ca;  // DIR/permissions_ca.pem: signer of the documents
  std::string governance;      // DIR/governance.p7s: the domain's rules
  std::string certificate;     // DIR/NAME_cert.pem
  std::string private_key;     // DIR/NAME_key.pem
  std::string permissions;     // DIR/NAME_permissions.p7s: what NAME may do
};

/**
 * The files of identity `name` in `dir`.
 * @throws Error kBadValue when name is empty or not a plain file name,
 *         kFileNotFound naming the first file that cannot be read.
 */
SecurityFiles FindSecurityFiles(const std::string& dir, const std::string& name);

/**
 * Sets the DDS Security properties of a participant QoS for
 * endpoint.identity in endpoint.security_dir: the three plugins and the
 * six files, as `file:` URIs. Does nothing when security_dir is empty.
 * @throws as FindSecurityFiles, before qos is touched.
 */
void SetSecurity(dds_qos* qos, const Endpoint& endpoint);

}  // namespace semap::dds
