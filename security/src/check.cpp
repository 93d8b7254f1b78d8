// The checks a process runs on its security files before it creates a
// participant (libcrypto), so a bad file is one line naming it, not a vendor
// plugin's log and a participant that never matches.
#include <fnmatch.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>

#include "kairos/security/security.hpp"

namespace kairos::security {

namespace {

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using CtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

struct Ctx {
  std::string dir;
  std::string fix() const { return "(make the directory again: kairos security init " + dir + ")"; }
  // For a topic the permissions lack: a per-vehicle one means too few agents.
  std::string fix(const std::string& topic) const {
    if (topic.find("/vehicle/") == std::string::npos) return fix();
    return "(make the directory again for every vehicle of the run: kairos security init " + dir + " --agents N)";
  }
};

BioPtr open_file(const Ctx& c, const std::string& path) {
  if (access(path.c_str(), F_OK) != 0)
    throw ConfigError(path + ": missing " + c.fix());
  if (access(path.c_str(), R_OK) != 0)
    throw ConfigError(path + ": not readable: " + std::strerror(errno) + " (make it readable by this user, chmod u+r)");
  BioPtr b(BIO_new_file(path.c_str(), "r"));
  if (!b) throw ConfigError(path + ": cannot open: " + std::strerror(errno) + " (check the file's permissions)");
  return b;
}

X509Ptr read_cert(const Ctx& c, const std::string& path) {
  BioPtr b = open_file(c, path);
  X509Ptr x(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!x) throw ConfigError(path + ": not a PEM certificate " + c.fix());
  return x;
}

std::string asn1_time(const ASN1_TIME* t) {
  BioPtr b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  char* p = nullptr;
  const long n = BIO_get_mem_data(b.get(), &p);
  return std::string(p, static_cast<std::size_t>(n));
}

void check_dates(const Ctx& c, const std::string& path, X509* x) {
  if (X509_cmp_current_time(X509_get0_notAfter(x)) <= 0)
    throw ConfigError(path + ": certificate expired on " + asn1_time(X509_get0_notAfter(x)) + " " + c.fix());
  if (X509_cmp_current_time(X509_get0_notBefore(x)) >= 0)
    throw ConfigError(path + ": certificate not valid before " + asn1_time(X509_get0_notBefore(x)) +
                      " (check this host's clock)");
}

StorePtr store_of(X509* ca) {
  StorePtr s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), ca);
  return s;
}

void verify_cert(const Ctx& c, const std::string& path, X509* x, X509* ca, const std::string& ca_path) {
  StorePtr s = store_of(ca);
  CtxPtr v(X509_STORE_CTX_new());
  X509_STORE_CTX_init(v.get(), s.get(), x, nullptr);
  if (X509_verify_cert(v.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(v.get());
    throw ConfigError(path + ": not issued by " + ca_path + " (" + X509_verify_cert_error_string(err) + ") " + c.fix());
  }
}

// The signed document's content after checking its S/MIME signature against the permissions CA.
std::string verified_document(const Ctx& c, const std::string& path, X509* ca, const std::string& ca_path) {
  BioPtr b = open_file(c, path);
  BIO* content = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(b.get(), &content));
  BioPtr content_owner(content);
  if (!p7) throw ConfigError(path + ": not an S/MIME signed document " + c.fix());
  StorePtr s = store_of(ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, s.get(), content, out.get(), PKCS7_TEXT) != 1) {
    ERR_clear_error();
    throw ConfigError(path + ": signature does not verify with " + ca_path + " " + c.fix());
  }
  char* p = nullptr;
  const long n = BIO_get_mem_data(out.get(), &p);
  return std::string(p, static_cast<std::size_t>(n));
}

// Text of every <tag>...</tag> inside text (no nesting of the same tag in these documents).
std::vector<std::string> elements(const std::string& text, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open = "<" + tag, close = "</" + tag + ">";
  std::size_t pos = 0;
  while ((pos = text.find(open, pos)) != std::string::npos) {
    const std::size_t gt = text.find('>', pos);
    if (gt == std::string::npos) break;
    if (text[pos + open.size()] != '>' && text[pos + open.size()] != ' ') {
      pos = gt;
      continue;
    }
    const std::size_t end = text.find(close, gt);
    if (end == std::string::npos) break;
    out.push_back(text.substr(gt + 1, end - gt - 1));
    pos = end + close.size();
  }
  return out;
}

std::string trim(std::string s) {
  s.erase(0, s.find_first_not_of(" \t\r\n"));
  s.erase(s.find_last_not_of(" \t\r\n") + 1);
  return s;
}

std::time_t parse_utc(const std::string& s) {
  std::tm tm{};
  if (!strptime(s.c_str(), "%Y-%m-%dT%H:%M:%S", &tm)) return 0;
  return timegm(&tm);
}

// Does an allow_rule's <tag> block of the grant allow topic?
bool allows(const std::string& grant, const std::string& tag, const std::string& topic) {
  for (const std::string& rule : elements(grant, "allow_rule"))
    for (const std::string& block : elements(rule, tag))
      for (const std::string& t : elements(block, "topic"))
        if (fnmatch(trim(t).c_str(), topic.c_str(), 0) == 0) return true;
  return false;
}

void check_permissions(const Ctx& c, const std::string& path, const std::string& doc, X509* cert,
                       const Grant& need) {
  const std::string subject = [&] {
    BioPtr b(BIO_new(BIO_s_mem()));
    X509_NAME_print_ex(b.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
    char* p = nullptr;
    const long n = BIO_get_mem_data(b.get(), &p);
    return std::string(p, static_cast<std::size_t>(n));
  }();
  for (const std::string& grant : elements(doc, "grant")) {
    const auto subj = elements(grant, "subject_name");
    if (subj.empty() || trim(subj[0]) != subject) continue;
    const auto validity = elements(grant, "validity");
    if (!validity.empty()) {
      const auto nb = elements(validity[0], "not_before"), na = elements(validity[0], "not_after");
      const std::time_t now = std::time(nullptr);
      if (!na.empty() && parse_utc(trim(na[0])) <= now)
        throw ConfigError(path + ": the grant for " + subject + " expired on " + trim(na[0]) + " " + c.fix());
      if (!nb.empty() && parse_utc(trim(nb[0])) > now)
        throw ConfigError(path + ": the grant for " + subject + " is not valid before " + trim(nb[0]) +
                          " (check this host's clock)");
    }
    for (const std::string& t : need.publish)
      if (!allows(grant, "publish", t))
        throw ConfigError(path + ": does not allow " + need.identity + " to publish " + t + " " + c.fix(t));
    for (const std::string& t : need.subscribe)
      if (!allows(grant, "subscribe", t))
        throw ConfigError(path + ": does not allow " + need.identity + " to subscribe to " + t + " " + c.fix(t));
    return;
  }
  throw ConfigError(path + ": no grant for " + subject + " " + c.fix());
}

}  // namespace

dds::Security check(const std::string& dir_in, const std::string& identity, std::size_t agents) {
  std::string dir = dir_in;
  if (!dir.empty() && dir[0] != '/') {
    char cwd[4096];
    if (getcwd(cwd, sizeof cwd)) dir = std::string(cwd) + "/" + dir;
  }
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  const Ctx c{dir_in};
  const Grant need = grant_for(identity, agents);
  dds::Security s;
  s.identity_ca = dir + "/identity_ca.pem";
  s.permissions_ca = dir + "/permissions_ca.pem";
  s.governance = dir + "/governance.p7s";
  s.identity_cert = dir + "/" + identity + "/cert.pem";
  s.private_key = dir + "/" + identity + "/key.pem";
  s.permissions = dir + "/" + identity + "/permissions.p7s";

  X509Ptr id_ca = read_cert(c, s.identity_ca);
  check_dates(c, s.identity_ca, id_ca.get());
  X509Ptr perm_ca = read_cert(c, s.permissions_ca);
  check_dates(c, s.permissions_ca, perm_ca.get());
  X509Ptr cert = read_cert(c, s.identity_cert);
  check_dates(c, s.identity_cert, cert.get());
  verify_cert(c, s.identity_cert, cert.get(), id_ca.get(), s.identity_ca);

  struct stat st {};
  if (stat(s.private_key.c_str(), &st) == 0 && (st.st_mode & 0077) != 0)
    throw ConfigError(s.private_key + ": readable by others (mode " + [&] {
      char m[8];
      std::snprintf(m, sizeof m, "%03o", st.st_mode & 0777);
      return std::string(m);
    }() + "): chmod 600 " + s.private_key);
  {
    BioPtr b = open_file(c, s.private_key);
    KeyPtr key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
    if (!key) throw ConfigError(s.private_key + ": not an unencrypted PEM private key " + c.fix());
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      throw ConfigError(s.private_key + ": does not belong to " + s.identity_cert + " " + c.fix());
    }
  }
  const std::string gov = verified_document(c, s.governance, perm_ca.get(), s.permissions_ca);
  if (gov.find("<domain_access_rules>") == std::string::npos)
    throw ConfigError(s.governance + ": not a governance document " + c.fix());
  const std::string perm = verified_document(c, s.permissions, perm_ca.get(), s.permissions_ca);
  check_permissions(c, s.permissions, perm, cert.get(), need);
  return s;
}

}  // namespace kairos::security

namespace kairos::security {

std::string check_run(const std::string& dir, std::size_t agents, int domain, const std::vector<dds::Vendor>& vendors) {
  for (const dds::Vendor v : vendors)
    if (v != vendors.front())
      return std::string("--secure with mixed vendors (") + dds::to_string(vendors.front()) + " and " + dds::to_string(v) +
             "): the DDS Security handshake between Cyclone DDS 0.10 and Fast DDS 2.9 fails (they encode the DH public key "
             "differently: cyclonedds#1547, Fast-DDS#3259) and the run would hang; give every process the same --dds";
  if (domain > kMaxSecureDomainId)
    return "--secure: domain " + std::to_string(domain) + " is above " + std::to_string(kMaxSecureDomainId) +
           ", the highest DDS Security allows on Cyclone (use --domain 1-" + std::to_string(kMaxSecureDomainId) + ")";
  try {
    check(dir, sim_identity(), agents);
    check(dir, planner_identity(), agents);
    for (std::size_t i = 0; i < agents; ++i) check(dir, agent_identity(i), agents);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace kairos::security
