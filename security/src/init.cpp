// `kairos security init`: the PKI, governance and permissions, made with the
// openssl command-line tool (Debian package openssl). The tool, not libcrypto:
// each step is a documented openssl command a user can repeat or audit by hand
// (docs/security.md), and kairos carries no certificate-building code.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kairos/security/security.hpp"

namespace kairos::security {

namespace {

constexpr const char* kOrg = "kairos";

// Runs openssl with args (umask 077, stdout/stderr to a log); throws on failure.
void openssl(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid < 0) throw ConfigError(std::string("security init: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    umask(077);
    if (FILE* f = std::fopen(log.c_str(), "a")) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    std::vector<char*> argv;
    static char name[] = "openssl";
    argv.push_back(name);
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp("openssl", argv.data());
    _exit(127);
  }
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
    throw ConfigError("security init: the openssl command was not found (install it: apt-get install openssl)");
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    std::string cmd = "openssl";
    for (const std::string& a : args) cmd += " " + a;
    throw ConfigError("security init: '" + cmd + "' failed (see " + log + ")");
  }
}

void mkdir_mode(const std::string& path, mode_t mode) {
  if (mkdir(path.c_str(), mode) != 0 && errno != EEXIST)
    throw ConfigError("security init: cannot create " + path + ": " + std::strerror(errno) + " (choose another DIR)");
  chmod(path.c_str(), mode);
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
  if (!f.flush()) throw ConfigError("security init: cannot write " + path + " (check the directory's permissions)");
}

std::string utc(std::time_t t) {
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string subject_dn(const std::string& cn) { return "/O=" + std::string(kOrg) + "/CN=" + cn; }
// The same name in the RFC 4514 form the permissions use.
std::string subject_rfc(const std::string& cn) { return "CN=" + cn + ",O=" + kOrg; }

std::string governance_xml(Protection p) {
  const char* kind = p == Protection::Encrypt ? "ENCRYPT" : "SIGN";
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n"
       "      <domains><id_range><min>0</min><max>"
    << kMaxSecureDomainId
    << "</max></id_range></domains>\n"
       "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>" << kind << "</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>" << kind << "</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>" << kind << "</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>kairos/*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>" << kind << "</metadata_protection_kind>\n"
       "          <data_protection_kind>" << kind << "</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x.str();
}

std::string topics_xml(const char* tag, const std::vector<std::string>& topics) {
  if (topics.empty()) return "";
  std::string x = std::string("        <") + tag + ">\n          <topics>\n";
  for (const std::string& t : topics) x += "            <topic>" + t + "</topic>\n";
  return x + "          </topics>\n        </" + tag + ">\n";
}

std::string permissions_xml(const Grant& g, std::time_t from, std::time_t to) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n"
       "    <grant name=\"" << g.identity << "\">\n"
       "      <subject_name>" << subject_rfc(g.identity) << "</subject_name>\n"
       "      <validity><not_before>" << utc(from) << "</not_before><not_after>" << utc(to) << "</not_after></validity>\n"
       "      <allow_rule>\n"
       "        <domains><id_range><min>0</min><max>" << kMaxSecureDomainId << "</max></id_range></domains>\n"
    << topics_xml("publish", g.publish) << topics_xml("subscribe", g.subscribe)
    << "      </allow_rule>\n"
       "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x.str();
}

}  // namespace

void init(const InitOptions& o) {
  if (o.dir.empty()) throw ConfigError("security init: no directory given (kairos security init DIR)");
  if (o.agents < 1) throw ConfigError("security init: --agents must be at least 1");
  const std::string& d = o.dir;
  mkdir_mode(d, 0755);
  mkdir_mode(d + "/ca", 0700);
  const std::string log = d + "/ca/openssl.log";
  std::remove(log.c_str());
  const std::string days = std::to_string(o.days);
  // Certificates start an hour back, so hosts whose clocks differ a little agree.
  const std::time_t now = std::time(nullptr) - 3600;
  const auto key = [&](const std::string& path) {
    openssl({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", path}, log);
    chmod(path.c_str(), 0600);
  };
  const auto ca = [&](const std::string& name, const std::string& cn) {
    key(d + "/ca/" + name + ".key");
    openssl({"req", "-x509", "-new", "-sha256", "-days", std::to_string(o.days + 1), "-key", d + "/ca/" + name + ".key",
             "-subj", subject_dn(cn), "-out", d + "/" + name + ".pem"},
            log);
    chmod((d + "/" + name + ".pem").c_str(), 0644);
  };
  ca("identity_ca", "kairos identity CA");
  ca("permissions_ca", "kairos permissions CA");

  const auto sign = [&](const std::string& xml_path, const std::string& out) {
    openssl({"smime", "-sign", "-text", "-in", xml_path, "-out", out, "-signer", d + "/permissions_ca.pem", "-inkey",
             d + "/ca/permissions_ca.key"},
            log);
    chmod(out.c_str(), 0644);
  };
  write_file(d + "/governance.xml", governance_xml(o.protection));
  sign(d + "/governance.xml", d + "/governance.p7s");

  std::vector<std::string> ids{sim_identity(), planner_identity(), monitor_identity()};
  for (std::size_t i = 0; i < o.agents; ++i) ids.push_back(agent_identity(i));
  int serial = 1;
  for (const std::string& id : ids) {
    const std::string sub = d + "/" + id;
    mkdir_mode(sub, 0755);
    key(sub + "/key.pem");
    openssl({"req", "-new", "-sha256", "-key", sub + "/key.pem", "-subj", subject_dn(id), "-out", sub + "/cert.csr"}, log);
    openssl({"x509", "-req", "-sha256", "-days", days, "-in", sub + "/cert.csr", "-CA", d + "/identity_ca.pem", "-CAkey",
             d + "/ca/identity_ca.key", "-set_serial", std::to_string(serial++), "-out", sub + "/cert.pem"},
            log);
    std::remove((sub + "/cert.csr").c_str());
    chmod((sub + "/cert.pem").c_str(), 0644);
    write_file(sub + "/permissions.xml", permissions_xml(grant_for(id, o.agents), now, now + 86400L * o.days));
    sign(sub + "/permissions.xml", sub + "/permissions.p7s");
  }
}

}  // namespace kairos::security
