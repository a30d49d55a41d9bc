#include "security/security.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

extern char** environ;

namespace mcq::dds::security {

namespace fs = std::filesystem;
using topology::Process;

namespace {

std::mutex g_mutex;
std::optional<Settings> g_process_settings;

// ---- small OpenSSL wrappers ---------------------------------------------------
struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
using BioPtr = std::unique_ptr<BIO, BioFree>;
using X509Ptr = std::unique_ptr<X509, X509Free>;
using KeyPtr = std::unique_ptr<EVP_PKEY, KeyFree>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Pkcs7Free>;

std::string opensslError() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unknown error";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

void requireReadable(const std::string& path, const char* what) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw SecurityError(std::string("DDS security: ") + what + " " + path + " is missing");
  if (!fs::is_regular_file(path, ec))
    throw SecurityError(std::string("DDS security: ") + what + " " + path + " is not a file");
  if (::access(path.c_str(), R_OK) != 0)
    throw SecurityError(std::string("DDS security: ") + what + " " + path + " is not readable");
}

BioPtr openFile(const std::string& path) {
  BioPtr b(BIO_new_file(path.c_str(), "r"));
  if (!b) throw SecurityError("DDS security: cannot open " + path + ": " + opensslError());
  return b;
}

X509Ptr readCert(const std::string& path, const char* what) {
  requireReadable(path, what);
  auto bio = openFile(path);
  X509Ptr x(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!x) throw SecurityError(std::string("DDS security: ") + what + " " + path + " is not a PEM certificate (" + opensslError() + ")");
  return x;
}

std::string timeText(const ASN1_TIME* t) {
  BioPtr mem(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(mem.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(mem.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string subjectOf(X509* x) {
  BioPtr mem(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(mem.get(), X509_get_subject_name(x), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(mem.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

void requireValidNow(X509* x, const std::string& path, const char* what) {
  if (X509_cmp_current_time(X509_get0_notBefore(x)) > 0)
    throw SecurityError(std::string("DDS security: ") + what + " " + path + " is not valid yet (from " +
                        timeText(X509_get0_notBefore(x)) + ")");
  if (X509_cmp_current_time(X509_get0_notAfter(x)) < 0)
    throw SecurityError(std::string("DDS security: ") + what + " " + path + " expired on " +
                        timeText(X509_get0_notAfter(x)) + " (make a new key folder: ./mcq keys DIR)");
}

std::string stripSpacesAfterCommas(std::string s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == ' ' && i > 0 && s[i - 1] == ',') continue;
    out.push_back(s[i]);
  }
  return out;
}

// An S/MIME document signed by the CA; returns its content.
std::string checkSigned(const std::string& path, const char* what, X509* ca) {
  requireReadable(path, what);
  auto bio = openFile(path);
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(bio.get(), &content_raw));
  BioPtr content(content_raw);
  if (!p7) throw SecurityError(std::string("DDS security: ") + what + " " + path + " is not an S/MIME signed document (" + opensslError() + ")");
  BioPtr out(BIO_new(BIO_s_mem()));
  // The signature is checked here; who signed it just below (the CA itself,
  // not a chain to it: the CA signs the documents directly).
  if (PKCS7_verify(p7.get(), nullptr, nullptr, content.get(), out.get(), PKCS7_TEXT | PKCS7_NOVERIFY) != 1)
    throw SecurityError(std::string("DDS security: ") + what + " " + path + ": bad signature (" + opensslError() + ")");
  STACK_OF(X509)* signers = PKCS7_get0_signers(p7.get(), nullptr, 0);
  bool by_ca = false;
  for (int i = 0; signers && i < sk_X509_num(signers); ++i)
    if (X509_cmp(sk_X509_value(signers, i), ca) == 0) by_ca = true;
  sk_X509_free(signers);
  if (!by_ca)
    throw SecurityError(std::string("DDS security: ") + what + " " + path + " is not signed by the folder's CA (ca_cert.pem)");
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// ---- running openssl ---------------------------------------------------------
void run(const MakeOptions& o, const std::vector<std::string>& args, const std::string& log_path) {
  std::vector<std::string> argv_s{o.openssl};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, o.openssl.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  std::string line;
  for (const auto& a : argv_s) line += (line.empty() ? "" : " ") + a;
  if (rc != 0)
    throw SecurityError("cannot run " + o.openssl + " (" + std::strerror(rc) +
                        "): install the Debian package openssl (./mcq setup)");
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log_path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    throw SecurityError("key folder: `" + line + "` failed: " + text);
  }
}

std::string utcText(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

void writeFile(const fs::path& p, const std::string& text, fs::perms perms = fs::perms::owner_read | fs::perms::owner_write) {
  std::ofstream out(p, std::ios::trunc);
  out << text;
  if (!out) throw SecurityError("key folder: cannot write " + p.string());
  out.close();
  fs::permissions(p, perms);
}

constexpr const char* kOpensslConfig = R"(# Certificate extensions of the MCQ mission key folder (mcq_keys).
[req]
distinguished_name = dn
[dn]
[v3_ca]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[v3_id]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyEncipherment, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
)";

constexpr std::array kRoles{Process::Sim, Process::Flight, Process::Ground};

// Topics between the ground and the flight whose content is encrypted.
bool encryptedTopic(std::string_view t) {
  return t == topics::kPlan.name || t == topics::kPlanAck.name || t == topics::kCommand.name ||
         t == topics::kCommandAck.name || t == topics::kMapRequest.name;
}

}  // namespace

Settings settingsFromEnvironment() {
  Settings s;
  if (const char* v = std::getenv("MCQ_SECURITY"); v && *v) {
    const std::string x = v;
    if (x == "off" || x == "0") s.enabled = false;
    else if (x != "on" && x != "1")
      throw SecurityError("MCQ_SECURITY must be 'on' or 'off', got '" + x + "'");
  }
  if (const char* k = std::getenv("MCQ_KEYS"); k && *k) s.keys_dir = k;
  return s;
}

Settings processSettings() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_process_settings) return *g_process_settings;
  return settingsFromEnvironment();
}

void setProcessSettings(const Settings& s) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_process_settings = s;
}

Settings settingsFromOptions(const std::string& keys_dir, bool no_security) {
  Settings s = settingsFromEnvironment();
  if (!keys_dir.empty()) s.keys_dir = keys_dir;
  if (no_security) s.enabled = false;
  return s;
}

std::string_view roleName(Process role) {
  switch (role) {
    case Process::Sim: return "sim";
    case Process::Flight: return "flight";
    case Process::Ground: return "ground";
  }
  return "?";
}

std::string subjectName(Process role) { return "CN=" + std::string(topology::processName(role)) + ",O=MCQ"; }

RoleFiles roleFiles(const std::string& keys_dir, Process role) {
  const fs::path d(keys_dir);
  const std::string r(roleName(role));
  return {(d / "ca_cert.pem").string(), (d / (r + "_cert.pem")).string(), (d / (r + "_key.pem")).string(),
          (d / "governance.p7s").string(), (d / ("permissions_" + r + ".p7s")).string()};
}

void checkRoleFiles(const std::string& keys_dir, Process role) {
  std::error_code ec;
  if (keys_dir.empty())
    throw SecurityError("DDS security is on but no key folder is given: pass --keys DIR or set MCQ_KEYS "
                        "(make one with ./mcq keys DIR), or switch security off with --no-security or MCQ_SECURITY=off");
  if (!fs::is_directory(keys_dir, ec))
    throw SecurityError("DDS security: key folder " + keys_dir + " does not exist (make one with ./mcq keys " + keys_dir + ")");
  const RoleFiles f = roleFiles(keys_dir, role);
  auto ca = readCert(f.ca_cert, "CA certificate");
  requireValidNow(ca.get(), f.ca_cert, "CA certificate");
  auto cert = readCert(f.cert, "identity certificate");
  requireValidNow(cert.get(), f.cert, "identity certificate");
  {
    KeyPtr ca_pub(X509_get_pubkey(ca.get()));
    if (!ca_pub || X509_verify(cert.get(), ca_pub.get()) != 1) {
      ERR_clear_error();
      throw SecurityError("DDS security: identity certificate " + f.cert + " is not signed by the CA " + f.ca_cert);
    }
  }
  requireReadable(f.key, "private key");
  {
    auto bio = openFile(f.key);
    KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key) throw SecurityError("DDS security: private key " + f.key + " is not a PEM private key (" + opensslError() + ")");
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      throw SecurityError("DDS security: private key " + f.key + " does not belong to " + f.cert);
    }
  }
  checkSigned(f.governance, "governance", ca.get());
  const std::string perms = checkSigned(f.permissions, "permissions", ca.get());
  const std::string subject = subjectOf(cert.get());
  bool granted = false;
  for (std::size_t p = perms.find("<subject_name>"); p != std::string::npos; p = perms.find("<subject_name>", p + 1)) {
    const std::size_t b = p + 14, e = perms.find("</subject_name>", b);
    if (e == std::string::npos) break;
    if (stripSpacesAfterCommas(perms.substr(b, e - b)) == stripSpacesAfterCommas(subject)) granted = true;
  }
  if (!granted)
    throw SecurityError("DDS security: permissions " + f.permissions + " grant nothing to '" + subject + "', the subject of " +
                        f.cert + " (subject_name must be written in RFC 2253 order)");
}

std::string governanceXml() {
  std::ostringstream o;
  o << R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- MCQ mission governance (mcq_keys; docs/security.md). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
)";
  auto rule = [&](std::string_view expr, bool encrypt) {
    o << "        <topic_rule>\n"
      << "          <topic_expression>" << expr << "</topic_expression>\n"
      << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      << "          <enable_liveliness_protection>false</enable_liveliness_protection>\n"
      << "          <enable_read_access_control>true</enable_read_access_control>\n"
      << "          <enable_write_access_control>true</enable_write_access_control>\n"
      << "          <metadata_protection_kind>" << (encrypt ? "ENCRYPT" : "NONE") << "</metadata_protection_kind>\n"
      << "          <data_protection_kind>" << (encrypt ? "ENCRYPT" : "NONE") << "</data_protection_kind>\n"
      << "        </topic_rule>\n";
  };
  std::vector<std::string_view> done;
  for (const auto& r : topology::kRoutes) {
    if (!encryptedTopic(r.topic) || std::find(done.begin(), done.end(), r.topic) != done.end()) continue;
    done.push_back(r.topic);
    rule(r.topic, true);
  }
  rule("*", false);  // every other topic: access control, RTPS messages signed
  o << R"(      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
  return o.str();
}

std::string permissionsXml(Process role, const std::string& not_before, const std::string& not_after) {
  std::vector<std::string_view> pub, sub;
  auto add = [](std::vector<std::string_view>& v, std::string_view t) {
    if (std::find(v.begin(), v.end(), t) == v.end()) v.push_back(t);
  };
  for (const auto& r : topology::kRoutes) {
    if (topology::publishes(role, r.topic)) {
      add(pub, r.topic);
      add(sub, r.topic);
    }
    if (topology::subscribes(role, r.topic)) add(sub, r.topic);
  }
  std::ostringstream o;
  o << R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of )" << topology::processName(role) << R"( (mcq_keys, from the topology of idl/dds/topology.hpp). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" << topology::processName(role) << R"(">
      <subject_name>)" << subjectName(role) << R"(</subject_name>
      <validity><not_before>)" << not_before << "</not_before><not_after>" << not_after << R"(</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics>
)";
  for (auto t : pub) o << "            <topic>" << t << "</topic>\n";
  o << R"(          </topics>
        </publish>
        <subscribe>
          <topics>
)";
  for (auto t : sub) o << "            <topic>" << t << "</topic>\n";
  o << R"(          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return o.str();
}

void makeKeyFolder(const std::string& dir, const MakeOptions& o) {
  if (o.days < 1) throw SecurityError("key folder: validity must be at least 1 day, got " + std::to_string(o.days));
  std::error_code ec;
  const fs::path d(dir);
  if (fs::exists(d, ec) && !(fs::is_directory(d, ec) && fs::is_empty(d, ec)))
    throw SecurityError("key folder " + dir + " exists and is not empty (choose a new folder or remove it)");
  fs::create_directories(d, ec);
  if (ec) throw SecurityError("key folder: cannot create " + dir + ": " + ec.message());
  fs::permissions(d, fs::perms::owner_all, ec);
  const std::string cnf = (d / ".openssl.cnf").string(), log = (d / ".openssl.log").string();
  writeFile(cnf, kOpensslConfig);
  const std::string days = std::to_string(o.days);
  auto path = [&](const std::string& name) { return (d / name).string(); };

  run(o, {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", path("ca_key.pem")}, log);
  run(o, {"req", "-config", cnf, "-x509", "-new", "-key", path("ca_key.pem"), "-out", path("ca_cert.pem"), "-days", days,
          "-subj", "/O=MCQ/CN=MCQ Mission CA", "-sha256", "-extensions", "v3_ca"},
      log);
  int serial = 1;
  for (Process role : kRoles) {
    const std::string r(roleName(role));
    run(o, {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", path(r + "_key.pem")}, log);
    run(o, {"req", "-config", cnf, "-new", "-key", path(r + "_key.pem"), "-out", path(r + ".csr"), "-subj",
            "/O=MCQ/CN=" + std::string(topology::processName(role))},
        log);
    run(o, {"x509", "-req", "-in", path(r + ".csr"), "-CA", path("ca_cert.pem"), "-CAkey", path("ca_key.pem"),
            "-set_serial", std::to_string(++serial), "-days", days, "-sha256", "-extfile", cnf, "-extensions", "v3_id",
            "-out", path(r + "_cert.pem")},
        log);
    fs::remove(path(r + ".csr"), ec);
  }
  const std::time_t now = std::time(nullptr);
  const std::string nb = utcText(now - 3600), na = utcText(now + static_cast<std::time_t>(o.days) * 86400);
  writeFile(path("governance.xml"), governanceXml(), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
  run(o, {"smime", "-sign", "-in", path("governance.xml"), "-text", "-out", path("governance.p7s"), "-signer",
          path("ca_cert.pem"), "-inkey", path("ca_key.pem")},
      log);
  for (Process role : kRoles) {
    const std::string r(roleName(role));
    const std::string xml = path("permissions_" + r + ".xml");
    writeFile(xml, permissionsXml(role, nb, na), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
    run(o, {"smime", "-sign", "-in", xml, "-text", "-out", path("permissions_" + r + ".p7s"), "-signer",
            path("ca_cert.pem"), "-inkey", path("ca_key.pem")},
        log);
  }
  fs::remove(cnf, ec);
  fs::remove(log, ec);
  if (!o.keep_ca_key) fs::remove(path("ca_key.pem"), ec);
  // Every role's files must pass the checks the processes make.
  for (Process role : kRoles) checkRoleFiles(dir, role);
}

}  // namespace mcq::dds::security
