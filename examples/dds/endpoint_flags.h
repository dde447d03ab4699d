// SPDX-License-Identifier: Apache-2.0
// The flags every example client shares: --domain, --topic-prefix, and
// --security with --identity (each requires the other).
#pragma once

#include <CLI/CLI.hpp>

#include "dds/topics.h"

namespace semap::examples {

inline void AddEndpointFlags(CLI::App& app, semap::dds::Endpoint& ep) {
  app.add_option("--domain", ep.domain, "DDS domain id");
  app.add_option("--topic-prefix", ep.topic_prefix, "prefix of semap's topics");
  auto* security = app.add_option("--security", ep.security_dir,
                                  "DDS Security directory "
                                  "(scripts/make-security.sh)");
  auto* identity = app.add_option("--identity", ep.identity,
                                  "identity in the --security directory");
  security->needs(identity);
  identity->needs(security);
}

}  // namespace semap::examples
