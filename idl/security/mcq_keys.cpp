// mcq_keys: makes or checks a mission key folder for DDS-Security
// (docs/security.md). Exit codes: 0 ok, 2 usage or bad input, 3 a failure.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "security/security.hpp"

int main(int argc, char** argv) {
  namespace sec = mcq::dds::security;
  CLI::App app{"mcq_keys: make a mission key folder (CA, an identity per process, signed governance and "
               "permissions from the topology) with the openssl tool, or check one"};
  std::string dir;
  int days = 365;
  bool drop_ca_key = false, check = false, print = false;
  app.add_option("dir", dir, "key folder (created; must be empty or absent unless --check)")->required();
  app.add_option("--days", days, "validity of the certificates and permissions, days")->check(CLI::Range(1, 36500));
  app.add_flag("--drop-ca-key", drop_ca_key, "delete the CA's private key once everything is signed");
  app.add_flag("--check", check, "check an existing folder for every process instead of making one");
  app.add_flag("--print-permissions", print, "print the governance and every role's permissions, then exit");
  CLI11_PARSE(app, argc, argv);
  try {
    using mcq::dds::topology::Process;
    if (print) {
      std::printf("%s", sec::governanceXml().c_str());
      for (Process r : {Process::Sim, Process::Flight, Process::Ground})
        std::printf("%s", sec::permissionsXml(r, "NOT_BEFORE", "NOT_AFTER").c_str());
      return 0;
    }
    if (!check) sec::makeKeyFolder(dir, {days, !drop_ca_key, "openssl"});
    for (Process r : {Process::Sim, Process::Flight, Process::Ground}) sec::checkRoleFiles(dir, r);
    std::printf("%s %s: CA, identities and permissions of mcq_sim, mcq_flight, mcq_ground\n",
                check ? "key folder ok" : "key folder made", dir.c_str());
    return 0;
  } catch (const sec::SecurityError& e) {
    std::fprintf(stderr, "mcq_keys: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcq_keys: %s\n", e.what());
    return 3;
  }
}
