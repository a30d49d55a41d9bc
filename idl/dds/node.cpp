#include "dds/node.hpp"
#include "dds/transport_env.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>

namespace mcq::dds {

namespace {
std::mutex g_profiles_mutex;
bool g_profiles_loaded = false;

void loadProfilesOnce() {
  std::lock_guard<std::mutex> lock(g_profiles_mutex);
  if (g_profiles_loaded) return;
  {
    using fdds::Log;
    const char* env = std::getenv("MCQ_DDS_LOG");
    const std::string level = env && *env ? env : "warning";
    if (level == "error") Log::SetVerbosity(Log::Error);
    else if (level == "warning") Log::SetVerbosity(Log::Warning);
    else if (level == "info") Log::SetVerbosity(Log::Info);
    else throw DdsError("MCQ_DDS_LOG must be error, warning or info, got '" + level + "'");
    // A secure match logs "No key material yet" hundreds of times while the
    // crypto tokens are on their way: normal, and it would bury the rest.
    Log::SetErrorStringFilter(std::regex("^(?!No key material yet)"));
  }
  const std::string path = qosFilePath();
  if (!std::filesystem::exists(path)) throw DdsError("QoS profile file not found: " + path);
  // Fast DDS 2.9 does not read our file unless told; load it before any
  // default QoS is asked for.
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load QoS profile file " + path);
  g_profiles_loaded = true;
}
}  // namespace

std::string qosFilePath() {
  if (const char* env = std::getenv("MCQ_QOS_FILE"); env && *env) return env;
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    auto candidate = exe.parent_path().parent_path() / "share" / "mcq" / "mcq_qos.xml";
    if (std::filesystem::exists(candidate)) return candidate.string();
    candidate = exe.parent_path() / "mcq_qos.xml";
    if (std::filesystem::exists(candidate)) return candidate.string();
  }
  return MCQ_QOS_SOURCE_FILE;
}

int domainIdFromEnv(int fallback) {
  const char* env = std::getenv("MCQ_DOMAIN");
  if (!env || !*env) return fallback;
  char* end = nullptr;
  long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 232) throw DdsError(std::string("MCQ_DOMAIN must be an integer in 0..232, got '") + env + "'");
  return static_cast<int>(v);
}

std::string participantProfileFromEnv() {
  const auto choice = transportsFromEnv();
  if (choice.profile.empty()) throw DdsError(choice.error);
  return choice.profile;
}

Node::Node(const std::string& name, int domain_id, topology::Process role, const security::Settings& sec)
    : name_(name), role_(role), secure_(sec.enabled), domain_id_(domain_id) {
  loadProfilesOnce();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const std::string profile = participantProfileFromEnv();
  if (factory->get_participant_qos_from_profile(profile, qos_) != ReturnCode_t::RETCODE_OK)
    throw DdsError("no participant profile " + profile + " in " + qosFilePath());
  qos_.name(name);
  if (const auto id = participantIdFromEnv()) {
    if (*id < 0)
      throw DdsError(std::string("MCQ_DDS_PARTICIPANT_ID must be an integer in 0..119, got '") +
                     std::getenv("MCQ_DDS_PARTICIPANT_ID") + "'");
    qos_.wire_protocol().participant_id = *id;
  }
  if (sec.enabled) {
    // Checked first: Fast DDS only logs why a security plugin refused.
    security::checkRoleFiles(sec.keys_dir, role);
    const auto f = security::roleFiles(std::filesystem::absolute(sec.keys_dir).string(), role);
    auto& props = qos_.properties().properties();
    auto set = [&](const char* k, const std::string& v) { props.emplace_back(k, v); };
    set("dds.sec.auth.plugin", "builtin.PKI-DH");
    set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.ca_cert);
    set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.cert);
    set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.key);
    set("dds.sec.access.plugin", "builtin.Access-Permissions");
    set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.ca_cert);
    set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
    set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
    set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    keys_note_ = " with DDS security (key folder " + sec.keys_dir + ", identity " +
                 std::string(security::roleName(role)) + ": see the Fast DDS log above)";
  }
  waitset_.attach_condition(guard_);
  join();
}

void Node::join() {
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain_id_, qos_);
  if (!participant_)
    throw DdsError("cannot create participant '" + name_ + "' on domain " + std::to_string(domain_id_) + keys_note_);
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create publisher/subscriber for " + name_);
}

void Node::leave() {
  if (subscriber_) {
    std::vector<fdds::DataReader*> readers;
    subscriber_->get_datareaders(readers);
    for (auto* r : readers) waitset_.detach_condition(r->get_statuscondition());
  }
  if (participant_) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_.clear();
}

void Node::rejoin() {
  leave();
  join();
  for (auto& make : remake_) make();
  ++rejoins_;
}

Node::~Node() {
  leave();
  waitset_.detach_condition(guard_);
}

std::string Node::deniedNote(const char* topic, bool write) const {
  if (!secure_) return "";
  const bool allowed = write ? topology::publishes(role_, topic)
                             : topology::subscribes(role_, topic) || topology::publishes(role_, topic);
  if (allowed) return "";
  return std::string(": the permissions of ") + std::string(topology::processName(role_)) + " do not allow " +
         (write ? "writing" : "reading") + " it";
}

bool Node::wait(std::chrono::milliseconds timeout) {
  fdds::ConditionSeq active;
  const auto secs = static_cast<int32_t>(timeout.count() / 1000);
  const auto nsecs = static_cast<uint32_t>((timeout.count() % 1000) * 1000000);
  const auto rc = waitset_.wait(active, eprosima::fastrtps::Duration_t(secs, nsecs));
  if (guard_.get_trigger_value()) guard_.set_trigger_value(false);
  return rc == ReturnCode_t::RETCODE_OK;
}

void Node::wake() { guard_.set_trigger_value(true); }

}  // namespace mcq::dds
