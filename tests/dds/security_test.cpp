// SPDX-License-Identifier: Apache-2.0
// In-process tests of dds/security.cpp (no participant, no traffic): the
// files of an identity in a security directory, the Error naming the first
// missing one, identity names that are not plain, and the QoS properties
// that load the three built-in plugins and name the files as file: URIs.
#include "dds/security.h"

#include <dds/dds.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/common/expect_error.h"

namespace semap::dds {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the system temp dir, removed at the end.
class SecurityDir : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "semap-security-XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  void Touch(const std::string& name) { std::ofstream(dir_ / name) << "x\n"; }
  void TouchAll(const std::string& identity) {
    for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"}) {
      Touch(f);
    }
    for (const char* f : {"_cert.pem", "_key.pem", "_permissions.p7s"}) {
      Touch(identity + f);
    }
  }
  fs::path dir_;
};

std::string Prop(const dds_qos_t* qos, const char* name) {
  char* value = nullptr;
  if (!dds_qget_prop(qos, name, &value)) return "<unset>";
  std::string s = value;
  dds_free(value);
  return s;
}

TEST_F(SecurityDir, FindsTheFilesOfAnIdentity) {
  TouchAll("publisher");
  const SecurityFiles f = FindSecurityFiles(dir_.string(), "publisher");
  EXPECT_EQ(f.identity_ca, (dir_ / "identity_ca.pem").string());
  EXPECT_EQ(f.permissions_ca, (dir_ / "permissions_ca.pem").string());
  EXPECT_EQ(f.governance, (dir_ / "governance.p7s").string());
  EXPECT_EQ(f.certificate, (dir_ / "publisher_cert.pem").string());
  EXPECT_EQ(f.private_key, (dir_ / "publisher_key.pem").string());
  EXPECT_EQ(f.permissions, (dir_ / "publisher_permissions.p7s").string());
}

TEST_F(SecurityDir, NamesTheFirstMissingFile) {
  test::ExpectError([&] { FindSecurityFiles(dir_.string(), "publisher"); },
                    ErrorCode::kFileNotFound, "security",
                    test::Literal("cannot read " + (dir_ / "identity_ca.pem").string()));
  TouchAll("publisher");
  fs::remove(dir_ / "publisher_key.pem");
  test::ExpectError([&] { FindSecurityFiles(dir_.string(), "publisher"); },
                    ErrorCode::kFileNotFound, "security",
                    test::Literal("cannot read " + (dir_ / "publisher_key.pem").string()));
  // Another identity's files do not stand in.
  test::ExpectError([&] { FindSecurityFiles(dir_.string(), "semapd"); },
                    ErrorCode::kFileNotFound, "security", "semapd_cert\\.pem");
}

TEST_F(SecurityDir, ADirectoryIsNotAFile) {
  TouchAll("publisher");
  fs::remove(dir_ / "governance.p7s");
  fs::create_directory(dir_ / "governance.p7s");
  test::ExpectError([&] { FindSecurityFiles(dir_.string(), "publisher"); },
                    ErrorCode::kFileNotFound, "security", "governance\\.p7s");
}

TEST_F(SecurityDir, IdentityMustBeAPlainName) {
  TouchAll("publisher");
  for (const char* bad : {"", "..", "../publisher", "a b", "x/y"}) {
    test::ExpectError([&] { FindSecurityFiles(dir_.string(), bad); },
                      ErrorCode::kBadValue, "security", "not a plain name");
  }
}

TEST_F(SecurityDir, SetsThePluginAndFileProperties) {
  TouchAll("semapd");
  Endpoint ep;
  ep.security_dir = dir_.string();
  ep.identity = "semapd";
  dds_qos_t* qos = dds_create_qos();
  SetSecurity(qos, ep);
  EXPECT_EQ(Prop(qos, "dds.sec.auth.library.path"), "dds_security_auth");
  EXPECT_EQ(Prop(qos, "dds.sec.auth.library.init"), "init_authentication");
  EXPECT_EQ(Prop(qos, "dds.sec.crypto.library.path"), "dds_security_crypto");
  EXPECT_EQ(Prop(qos, "dds.sec.access.library.path"), "dds_security_ac");
  EXPECT_EQ(Prop(qos, "dds.sec.access.library.finalize"), "finalize_access_control");
  const std::string uri = "file:" + dir_.string() + "/";
  EXPECT_EQ(Prop(qos, "dds.sec.auth.identity_ca"), uri + "identity_ca.pem");
  EXPECT_EQ(Prop(qos, "dds.sec.auth.identity_certificate"), uri + "semapd_cert.pem");
  EXPECT_EQ(Prop(qos, "dds.sec.auth.private_key"), uri + "semapd_key.pem");
  EXPECT_EQ(Prop(qos, "dds.sec.access.permissions_ca"), uri + "permissions_ca.pem");
  EXPECT_EQ(Prop(qos, "dds.sec.access.governance"), uri + "governance.p7s");
  EXPECT_EQ(Prop(qos, "dds.sec.access.permissions"), uri + "semapd_permissions.p7s");
  dds_delete_qos(qos);
}

TEST_F(SecurityDir, NothingWithoutADirectory) {
  dds_qos_t* qos = dds_create_qos();
  SetSecurity(qos, Endpoint{});
  EXPECT_EQ(Prop(qos, "dds.sec.auth.library.path"), "<unset>");
  dds_delete_qos(qos);
}

TEST_F(SecurityDir, AMissingFileLeavesTheQosAlone) {
  Endpoint ep;
  ep.security_dir = dir_.string();
  ep.identity = "semapd";
  dds_qos_t* qos = dds_create_qos();
  test::ExpectError([&] { SetSecurity(qos, ep); }, ErrorCode::kFileNotFound,
                    "security", "identity_ca\\.pem");
  EXPECT_EQ(Prop(qos, "dds.sec.auth.library.path"), "<unset>");
  dds_delete_qos(qos);
}

}  // namespace
}  // namespace semap::dds
