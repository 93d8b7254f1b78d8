// `kairos security init DIR [--agents N] [--days D] [--protection sign|encrypt]`
// `kairos security check DIR IDENTITY [--agents N]`
#include <CLI/CLI.hpp>
#include <cstdio>

#include "kairos/node/exit_codes.hpp"
#include "kairos/security/security.hpp"

namespace kairos::security {

int cli_main(int argc, char** argv) {
  CLI::App app{"kairos security: DDS Security files for a swarm", "kairos security"};
  app.require_subcommand(1);
  InitOptions o;
  std::string protection = "encrypt";
  CLI::App* ini = app.add_subcommand("init", "write a PKI, governance and least-privilege permissions into DIR");
  ini->add_option("dir", o.dir, "directory to write (created)")->required();
  ini->add_option("--agents,-n", o.agents, "number of agents, ids 0..N-1 (default 4)")->check(CLI::Range(1, 100000));
  ini->add_option("--days", o.days, "validity of certificates and permissions in days (default 365)")
      ->check(CLI::Range(1, 36500));
  ini->add_option("--protection", protection, "sign or encrypt RTPS, discovery and topic data (default encrypt)")
      ->check(CLI::IsMember({"sign", "encrypt"}));
  std::string dir, identity;
  std::size_t agents = 0;
  CLI::App* chk = app.add_subcommand("check", "check one identity's files as a process would before it starts");
  chk->add_option("dir", dir, "security directory")->required();
  chk->add_option("identity", identity, "sim, planner, agent-<i> or monitor")->required();
  chk->add_option("--agents,-n", agents, "number of agents the sim must reach (default 0)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "kairos security: %s (see --help)\n", e.what());
    return node::kExitUsage;
  }
  try {
    if (ini->parsed()) {
      o.protection = protection == "sign" ? Protection::Sign : Protection::Encrypt;
      init(o);
      std::printf("kairos security: wrote %s (identities sim, planner, monitor, agent-0..agent-%zu; keep %s/ca private)\n",
                  o.dir.c_str(), o.agents - 1, o.dir.c_str());
    } else {
      check(dir, identity, agents);
      std::printf("kairos security: %s in %s: ok\n", identity.c_str(), dir.c_str());
    }
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "kairos security: %s\n", e.what());
    return node::kExitUsage;
  }
  return node::kExitOk;
}

}  // namespace kairos::security
