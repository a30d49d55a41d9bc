#pragma once
// DDS-Security for the three processes (docs/security.md): the key folder's
// layout, its checks, the governance and the per-role permissions generated
// from the topology (dds/topology.hpp), and the key folder maker (the openssl
// command-line tool). No Fast DDS here: the node layer (dds/node.cpp) turns a
// checked folder into the participant's security properties.
//
// A key folder holds
//   ca_cert.pem                    the mission CA (identity and permissions CA)
//   ca_key.pem                     its private key (only where keys are made; optional)
//   <role>_cert.pem, <role>_key.pem  one identity per process: sim, flight, ground
//   governance.p7s                 the domain's governance, signed by the CA
//   permissions_<role>.p7s         what each identity may publish and subscribe, signed by the CA
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

#include "dds/topology.hpp"

namespace mcq::dds::security {

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How a process takes part: with the key folder's identity of its role, or
// (switched off on purpose, e.g. to measure the cost) without security.
struct Settings {
  bool enabled = true;
  std::string keys_dir;  // required when enabled
};

// $MCQ_SECURITY ("off" switches security off; "on" or unset: on) and
// $MCQ_KEYS (the key folder). A bad $MCQ_SECURITY value throws.
Settings settingsFromEnvironment();
// What every Node of this process uses unless told otherwise: the settings
// given by setProcessSettings() (the binaries' --keys / --no-security), else
// the environment's.
Settings processSettings();
void setProcessSettings(const Settings& s);
// --keys DIR and --no-security of a binary over the environment's settings.
Settings settingsFromOptions(const std::string& keys_dir, bool no_security);

// "sim", "flight", "ground": the file name part of a role's identity.
std::string_view roleName(topology::Process role);
// "CN=mcq_flight,O=MCQ": the subject of a role's certificate (RFC 2253 order,
// as the permissions name it).
std::string subjectName(topology::Process role);

struct RoleFiles {
  std::string ca_cert, cert, key, governance, permissions;
};
RoleFiles roleFiles(const std::string& keys_dir, topology::Process role);

// Checks what a participant of `role` needs from the folder: every file is
// there and readable, the certificates parse, are valid now (not expired, not
// yet valid) and are signed by the folder's CA, the private key is the
// certificate's, the governance and permissions are S/MIME documents signed
// by the CA. Throws SecurityError naming the file and what is wrong.
void checkRoleFiles(const std::string& keys_dir, topology::Process role);

// The governance: no unauthenticated participant, join access control,
// discovery and liveliness encrypted, every RTPS message signed (GMAC), read
// and write access control on every topic; the mission topics between the
// ground and the flight (plans, commands, acks, map requests) encrypted.
std::string governanceXml();
// The permissions of a role: publish exactly the topics the topology says it
// publishes, subscribe to those it subscribes (and those it publishes: a
// writer may read its own topic back), on every domain 0..232; the rest is
// denied. Valid from `not_before` to `not_after` (UTC, "YYYY-MM-DDTHH:MM:SS").
std::string permissionsXml(topology::Process role, const std::string& not_before, const std::string& not_after);

struct MakeOptions {
  int days = 365;            // validity of the certificates and permissions
  bool keep_ca_key = true;   // false: the CA key is deleted once everything is signed
  std::string openssl = "openssl";  // the command-line tool (PATH is searched)
};
// Makes a fresh key folder at `dir` (created; must be empty or absent): CA,
// one identity per role, signed governance and permissions. Runs the openssl
// command-line tool; throws SecurityError with its message when a step fails.
void makeKeyFolder(const std::string& dir, const MakeOptions& options = {});

}  // namespace mcq::dds::security
