// DDS Security end to end: `kairos security init`, secure lockstep catches on
// each vendor, participants without or with the wrong rights on the run's
// domain, and bad files (one line, exit 3, within 10 s).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <future>
#include <thread>
#include <string>
#include <vector>

#include "process.hpp"

using kairos::test::fresh_dir;
using kairos::test::ProcessResult;
using kairos::test::read_file;
using kairos::test::read_json;
using kairos::test::run_process;
using namespace std::chrono_literals;

namespace {
const std::string kBin = KAIROS_BIN;
const std::string kAgent = KAIROS_AGENT_BIN;
const std::string kProbe = KAIROS_PROBE_BIN;
const std::string kScenario = std::string(KAIROS_SCENARIO_DIR) + "/catch.yaml";
// Domains kDomainBase + 0..14, reserved for this binary (tests/security/CMakeLists.txt);
// ctest runs the cases in parallel, so no two cases share one.
constexpr int kDomainBase = KAIROS_TEST_DOMAIN_BASE;
std::string domain(int i) { return std::to_string(kDomainBase + i); }

// One PKI for the whole binary (catch.yaml flies 2 agents).
const std::string& pki() {
  static const std::string dir = [] {
    const std::string d = fresh_dir("security-pki") + "/pki";
    const ProcessResult r = run_process({kBin, "security", "init", d, "--agents", "2"}, 60s);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return d;
  }();
  return dir;
}

// A copy of the PKI to break.
std::string pki_copy(const std::string& name) {
  const std::string d = fresh_dir("security-" + name) + "/pki";
  EXPECT_EQ(std::system(("cp -a '" + pki() + "' '" + d + "'").c_str()), 0);
  return d;
}

struct RunResult {
  ProcessResult proc;
  std::string csv;
  std::string dir;
};

RunResult kairos_run(const std::string& name, std::vector<std::string> extra) {
  RunResult r;
  r.dir = fresh_dir(name);
  std::vector<std::string> argv{kBin, "run", kScenario, "--out", r.dir, "--no-plot"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  r.proc = run_process(argv, 240s);
  r.csv = read_file(r.dir + "/trajectory.csv");
  return r;
}

// The plain lockstep run (Cyclone) on its own domain `dom`, the reference every
// secure run must equal.
const std::string& plain_lockstep_csv(int dom) {
  static const std::string csv = [dom] {
    const RunResult r = kairos_run("security-plain", {"--dds", "cyclone", "--domain", domain(dom)});
    EXPECT_EQ(r.proc.exit_code, 0) << r.proc.output;
    EXPECT_GT(r.csv.size(), 1000000u);
    return r.csv;
  }();
  return csv;
}

void expect_secure_run_equals_plain(const RunResult& r, int plain_dom) {
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.output;
  ASSERT_GT(r.csv.size(), 1000000u);
  EXPECT_TRUE(r.csv == plain_lockstep_csv(plain_dom)) << "secure trajectory.csv differs from the plain lockstep run";
}

// Lines of text that are not empty.
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string l = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    if (!l.empty()) out.push_back(l);
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  return out;
}

// `kairos run --secure dir` must refuse in one line naming `file`, exit 3, in < 10 s.
void expect_refused(const std::string& dir, const std::string& file, int dom, std::vector<std::string> extra = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> args{"--secure", dir, "--domain", domain(dom)};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = kairos_run("security-refused", args);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.proc.exit_code, 3) << r.proc.output;
  EXPECT_LT(s, 10.0);
  const auto l = lines(r.proc.output);
  ASSERT_EQ(l.size(), 1u) << r.proc.output;
  EXPECT_NE(l[0].find(file), std::string::npos) << l[0];
  EXPECT_NE(l[0].find("kairos security init"), std::string::npos) << l[0];
}

int mode_of(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return -1;
  return static_cast<int>(st.st_mode & 0777);
}
}  // namespace

TEST(SecurityInit, WritesAPrivateKeyPerIdentityAndLeastPrivilegeSignedPermissions) {
  const std::string& d = pki();
  EXPECT_EQ(mode_of(d + "/ca"), 0700);
  EXPECT_EQ(mode_of(d + "/ca/identity_ca.key"), 0600);
  EXPECT_EQ(mode_of(d + "/ca/permissions_ca.key"), 0600);
  for (const std::string id : {"sim", "planner", "monitor", "agent-0", "agent-1"}) {
    EXPECT_EQ(mode_of(d + "/" + id + "/key.pem"), 0600) << id;
    const ProcessResult r = run_process({kBin, "security", "check", d, id, "--agents", "2"}, 20s);
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  // The signature covers the document: the same text verifies, a changed one does not.
  const std::string p = d + "/agent-0/permissions.p7s";
  const std::string verify = "openssl smime -verify -in '" + p + "' -CAfile '" + d + "/permissions_ca.pem' -out /dev/null 2>/dev/null";
  EXPECT_EQ(std::system(verify.c_str()), 0);
  const std::string xml = read_file(d + "/agent-0/permissions.xml");
  EXPECT_NE(xml.find("<topic>kairos/vehicle/0/command</topic>"), std::string::npos);
  EXPECT_EQ(xml.find("kairos/vehicle/1/"), std::string::npos) << "agent 0 must not be granted vehicle 1's topics";
  const std::string tampered = pki_copy("tampered");
  const std::string tp = tampered + "/agent-0/permissions.p7s";
  ASSERT_EQ(std::system(("sed -i 's|kairos/vehicle/0/command|kairos/vehicle/1/command|' '" + tp + "'").c_str()), 0);
  const ProcessResult r = run_process({kBin, "security", "check", tampered, "agent-0"}, 20s);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("signature does not verify"), std::string::npos) << r.output;
}

TEST(SecureLockstep, CatchOnCycloneEqualsThePlainLockstepRunByteForByte) {
  expect_secure_run_equals_plain(kairos_run("security-cyclone", {"--secure", pki(), "--dds", "cyclone", "--domain", domain(1)}), 10);
}

TEST(SecureLockstep, CatchOnFastDdsEqualsThePlainLockstepRunByteForByte) {
  expect_secure_run_equals_plain(kairos_run("security-fastdds", {"--secure", pki(), "--dds", "fastdds", "--domain", domain(2)}), 11);
}

TEST(SecureLockstep, AParticipantWithoutCertificateSeesNoStateAndChangesNothing) {
  // The intruder answers every state of vehicle 0 it sees with thrust 0; on a
  // plain domain it takes vehicle 0 over (tests/system). Here it must see none.
  auto intruder = std::async(std::launch::async, [] {
    return run_process({kProbe, "--role", "intruder", "--dds", "cyclone", "--domain", domain(3), "--vehicle", "0",
                        "--thrust", "0", "--timeout-ms", "8000"},
                       60s);
  });
  const RunResult r = kairos_run("security-intruder", {"--secure", pki(), "--dds", "cyclone", "--domain", domain(3)});
  const ProcessResult in = intruder.get();
  EXPECT_EQ(in.exit_code, 4) << "the plain intruder must time out without a single state: " << in.output;
  expect_secure_run_equals_plain(r, 12);
}

// Agent 1's identity is valid (a participant holding it reads vehicle 1's
// states from the running sim) yet may not write vehicle 0's command, and the
// run does not change. The writer joins only once that reader has seen the
// run stepping. On Cyclone: the refusal is each participant's own access
// control, the same on both vendors (the Fast DDS case below); the Fast DDS
// secure catch itself is in label retry (CMakeLists.txt).
TEST(SecureLockstep, Agent1sIdentityCannotWriteVehicle0sCommand) {
  auto probes = std::async(std::launch::async, [] {
    const ProcessResult member =
        run_process({kProbe, "--secure", pki(), "--identity", "agent-1", "--dds", "cyclone", "--domain", domain(4),
                     "--role", "reader", "--type", "state", "--topic", "kairos/vehicle/1/state", "--count", "1",
                     "--any-sample", "--timeout-ms", "120000"},
                    150s);
    const ProcessResult writer =
        run_process({kProbe, "--secure", pki(), "--identity", "agent-1", "--dds", "cyclone", "--domain", domain(4),
                     "--role", "writer", "--type", "command", "--topic", "kairos/vehicle/0/command", "--count", "1000",
                     "--period-us", "1000", "--timeout-ms", "5000"},
                    60s);
    return std::make_pair(member, writer);
  });
  const RunResult r = kairos_run("security-agent1", {"--secure", pki(), "--dds", "cyclone", "--domain", domain(4)});
  const auto [member, writer] = probes.get();
  EXPECT_EQ(member.exit_code, 0) << member.output;
  EXPECT_EQ(writer.exit_code, 3) << writer.output;
  EXPECT_NE(writer.output.find("not allowed by the permissions"), std::string::npos) << writer.output;
  expect_secure_run_equals_plain(r, 13);
}

TEST(SecureProbe, Agent1sIdentityIsRefusedAsVehicle0sCommandWriterOnFastDds) {
  const ProcessResult w =
      run_process({kProbe, "--secure", pki(), "--identity", "agent-1", "--dds", "fastdds", "--domain", domain(14),
                   "--role", "writer", "--type", "command", "--topic", "kairos/vehicle/0/command", "--count", "1",
                   "--timeout-ms", "2000"},
                  30s);
  EXPECT_EQ(w.exit_code, 3) << w.output;
  EXPECT_NE(w.output.find("not allowed by the permissions"), std::string::npos) << w.output;
}

TEST(SecureProbe, TheMonitorReadsStatesAndIsRefusedAsAWriterOnEachVendor) {
  int i = 5;
  for (const std::string v : {"cyclone", "fastdds"}) {
    const std::string dom = domain(i++);
    auto sim = std::async(std::launch::async, [&] {
      return run_process({kProbe, "--secure", pki(), "--identity", "sim", "--dds", v, "--domain", dom, "--role", "writer",
                          "--type", "state", "--topic", "kairos/vehicle/0/state", "--count", "20", "--wait-matched", "1",
                          "--period-us", "20000", "--linger-ms", "500", "--timeout-ms", "20000"},
                         60s);
    });
    const ProcessResult mon =
        run_process({kProbe, "--secure", pki(), "--identity", "monitor", "--dds", v, "--domain", dom, "--role", "reader",
                     "--type", "state", "--topic", "kairos/vehicle/0/state", "--count", "20", "--timeout-ms", "20000"},
                    60s);
    EXPECT_EQ(mon.exit_code, 0) << v << ": " << mon.output;
    EXPECT_EQ(sim.get().exit_code, 0) << v;
    const ProcessResult w =
        run_process({kProbe, "--secure", pki(), "--identity", "monitor", "--dds", v, "--domain", dom, "--role", "writer",
                     "--type", "command", "--topic", "kairos/vehicle/0/command", "--count", "1", "--timeout-ms", "2000"},
                    30s);
    EXPECT_EQ(w.exit_code, 3) << v << ": " << w.output;
    EXPECT_NE(w.output.find("not allowed by the permissions"), std::string::npos) << v << ": " << w.output;
  }
}

TEST(SecureErrors, MissingCertificateIsOneLineExit3) {
  const std::string d = pki_copy("missing");
  ASSERT_EQ(std::remove((d + "/agent-1/cert.pem").c_str()), 0);
  expect_refused(d, d + "/agent-1/cert.pem", 7);
}

TEST(SecureErrors, ExpiredCertificateIsOneLineExit3) {
  const std::string d = pki_copy("expired");
  const std::string cmd = "cd '" + d + "' && openssl req -new -key sim/key.pem -subj /O=kairos/CN=sim -out x.csr 2>/dev/null && "
                          "openssl x509 -req -in x.csr -CA identity_ca.pem -CAkey ca/identity_ca.key -set_serial 99 "
                          "-days -1 -out sim/cert.pem 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  expect_refused(d, d + "/sim/cert.pem", 7);
}

TEST(SecureErrors, CertificateOfAnotherCaIsOneLineExit3) {
  const std::string d = pki_copy("wrongca");
  const std::string other = fresh_dir("security-other") + "/pki";
  ASSERT_EQ(run_process({kBin, "security", "init", other, "--agents", "1"}, 60s).exit_code, 0);
  ASSERT_EQ(std::system(("cp '" + other + "/planner/cert.pem' '" + other + "/planner/key.pem' '" + d + "/planner/'").c_str()), 0);
  expect_refused(d, d + "/planner/cert.pem", 7);
}

TEST(SecureErrors, UnreadableCertificateAndWorldReadableKeyAreOneLineExit3) {
  const std::string d = pki_copy("unreadable");
  // Root reads any mode, so "unreadable" is a certificate that is not PEM.
  ASSERT_EQ(std::system(("echo garbage > '" + d + "/agent-0/cert.pem'").c_str()), 0);
  expect_refused(d, d + "/agent-0/cert.pem", 7);
  const std::string k = pki_copy("worldkey");
  ASSERT_EQ(chmod((k + "/agent-0/key.pem").c_str(), 0644), 0);
  const RunResult r = kairos_run("security-worldkey-run", {"--secure", k, "--domain", domain(7)});
  EXPECT_EQ(r.proc.exit_code, 3);
  ASSERT_EQ(lines(r.proc.output).size(), 1u) << r.proc.output;
  EXPECT_NE(r.proc.output.find("chmod 600 " + k + "/agent-0/key.pem"), std::string::npos) << r.proc.output;
}

TEST(SecureErrors, PermissionsThatDoNotCoverTheRunAreOneLineExit3) {
  // Made for one agent: the sim may not publish vehicle 1's state, and there is no agent-1.
  const std::string d = fresh_dir("security-small") + "/pki";
  ASSERT_EQ(run_process({kBin, "security", "init", d, "--agents", "1"}, 60s).exit_code, 0);
  expect_refused(d, d + "/sim/permissions.p7s", 8);
  // Each executable checks its own files the same way.
  const auto t0 = std::chrono::steady_clock::now();
  const ProcessResult a = run_process({kAgent, "--id", "1", "--scenario", kScenario, "--secure", d, "--domain", domain(8)}, 20s);
  EXPECT_EQ(a.exit_code, 3) << a.output;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  ASSERT_EQ(lines(a.output).size(), 1u) << a.output;
  EXPECT_NE(a.output.find(d + "/agent-1/"), std::string::npos) << a.output;
}

TEST(SecureMixedVendors, EachStartOrderIsOneLineExit3InsteadOfAHang) {
  // Measured by hand (docs/security.md): sim+planner on Fast DDS with Cyclone
  // agents, and the reverse, never complete the handshake (the run waits for
  // its start timeout). kairos run says so at once, for both orders.
  for (const auto& order : std::vector<std::vector<std::string>>{
           {"--dds-sim", "fastdds", "--dds-planner", "fastdds", "--dds-agents", "cyclone"},
           {"--dds-sim", "cyclone", "--dds-planner", "cyclone", "--dds-agents", "fastdds"}}) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> args{"--secure", pki(), "--domain", domain(9)};
    args.insert(args.end(), order.begin(), order.end());
    const RunResult r = kairos_run("security-mixed", args);
    EXPECT_EQ(r.proc.exit_code, 3) << r.proc.output;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
    const auto l = lines(r.proc.output);
    ASSERT_EQ(l.size(), 1u) << r.proc.output;
    EXPECT_NE(l[0].find("mixed vendors"), std::string::npos) << l[0];
  }
}
