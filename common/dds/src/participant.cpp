#include "nr5g/dds/participant.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "nr5g/dds/security.hpp"

namespace nr5g::dds {

using eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::string(v) : fallback;
}

std::string source_config(const std::string& rel) { return std::string(NR5G_SOURCE_DIR) + "/config/dds/" + rel; }

/// Fast DDS keeps loaded profiles process-wide; load each file once.
void load_profiles_once(const std::string& file) {
  static std::mutex m;
  static std::vector<std::string> loaded;
  std::lock_guard<std::mutex> lock(m);
  for (const auto& f : loaded)
    if (f == file) return;
  if (!std::filesystem::exists(file)) throw DdsError("DDS profiles file not found: " + file);
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load DDS profiles from " + file + " (invalid XML? see the log above)");
  loaded.push_back(file);
}

}  // namespace

const char* qos_policy_name(uint32_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID:
      return "LATENCY_BUDGET";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case fdds::HISTORY_QOS_POLICY_ID:
      return "HISTORY";
    case fdds::RESOURCELIMITS_QOS_POLICY_ID:
      return "RESOURCE_LIMITS";
    case fdds::PRESENTATION_QOS_POLICY_ID:
      return "PRESENTATION";
    case fdds::PARTITION_QOS_POLICY_ID:
      return "PARTITION";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    default:
      return "OTHER";
  }
}

namespace detail {

void WriterListener::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) {
  c_->matched.store(s.current_count);
  spdlog::info("{}: writer {} a reader ({} matched)", c_->topic(), s.current_count_change > 0 ? "matched" : "lost",
               s.current_count);
}

void WriterListener::on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) {
  c_->deadline_missed.fetch_add(static_cast<uint64_t>(s.total_count_change));
  uint64_t suppressed = 0;
  if (deadline_log_.allow(suppressed))
    spdlog::debug("{}: offered deadline missed (total {}, {} similar suppressed)", c_->topic(), s.total_count,
                  suppressed);
}

void WriterListener::on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) {
  c_->incompatible_qos.fetch_add(static_cast<uint64_t>(s.total_count_change));
  spdlog::error(
      "{}: QoS MISMATCH - a reader requested an incompatible {} policy; it receives "
      "nothing from this writer (total {})",
      c_->topic(), qos_policy_name(s.last_policy_id), s.total_count);
}

void ReaderListenerBase::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) {
  c_->matched.store(s.current_count);
  spdlog::info("{}: reader {} a writer ({} matched)", c_->topic(), s.current_count_change > 0 ? "matched" : "lost",
               s.current_count);
}

void ReaderListenerBase::on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& s) {
  c_->deadline_missed.fetch_add(static_cast<uint64_t>(s.total_count_change));
  uint64_t suppressed = 0;
  if (deadline_log_.allow(suppressed))
    spdlog::debug("{}: requested deadline missed (total {}, {} similar suppressed)", c_->topic(), s.total_count,
                  suppressed);
}

void ReaderListenerBase::on_requested_incompatible_qos(fdds::DataReader*,
                                                       const fdds::RequestedIncompatibleQosStatus& s) {
  c_->incompatible_qos.fetch_add(static_cast<uint64_t>(s.total_count_change));
  spdlog::error(
      "{}: QoS MISMATCH - a writer offers an incompatible {} policy; this reader "
      "receives nothing from it (total {})",
      c_->topic(), qos_policy_name(s.last_policy_id), s.total_count);
}

void ReaderListenerBase::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  c_->lost.fetch_add(static_cast<uint64_t>(s.total_count_change));
  uint64_t suppressed = 0;
  if (lost_log_.allow(suppressed))
    spdlog::warn("{}: {} sample(s) lost (total {}, {} similar messages suppressed)", c_->topic(), s.total_count_change,
                 s.total_count, suppressed);
}

void ReaderListenerBase::note_writer(const fdds::SampleInfo& info, uint32_t seq) {
  std::array<uint8_t, 16> key{};
  const eprosima::fastrtps::rtps::octet* h = info.publication_handle.value;
  std::copy(h, h + key.size(), key.begin());
  if (!c_->note_writer(key, seq) || seq == 0) return;
  c_->joined_late.fetch_add(seq);
  spdlog::warn("{}: matched a writer after it had sent {} message(s): they never reached this reader", c_->topic(),
               seq);
}

void AfterSample::add(std::weak_ptr<std::function<void()>> hook) {
  hooks_.erase(std::remove_if(hooks_.begin(), hooks_.end(), [](const auto& w) { return w.expired(); }), hooks_.end());
  hooks_.push_back(std::move(hook));
}

void AfterSample::run() {
  for (const auto& w : hooks_)
    if (auto f = w.lock()) (*f)();
}

void ReaderListenerBase::on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& s) {
  c_->lost.fetch_add(static_cast<uint64_t>(s.total_count_change));
  spdlog::warn("{}: {} sample(s) rejected by DDS resource limits (total {})", c_->topic(), s.total_count_change,
               s.total_count);
}

}  // namespace detail

Participant::Participant(std::string process_name, const Options& options) : process_name_(std::move(process_name)) {
  profiles_file_ =
      !options.profiles_file.empty() ? options.profiles_file : env_or("NR5G_DDS_PROFILES", source_config("local.xml"));
  const std::string profile =
      !options.participant_profile.empty() ? options.participant_profile : env_or("NR5G_DDS_PARTICIPANT", "nr5g_local");
  if (options.domain >= 0) {
    domain_ = options.domain;
  } else {
    const std::string d = env_or("NR5G_DOMAIN", "0");
    char* end = nullptr;
    const long v = std::strtol(d.c_str(), &end, 10);
    if (end == d.c_str() || *end != '\0' || v < 0 || v > 232)
      throw DdsError("NR5G_DOMAIN='" + d + "' is not a DDS domain id in [0, 232]");
    domain_ = static_cast<int>(v);
  }
  load_profiles_once(env_or("NR5G_DDS_QOS", source_config("qos.xml")));
  load_profiles_once(profiles_file_);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // The profile's QoS with the process name as the participant name: what
  // other participants see on discovery (the evaluator records only the
  // stack's producers by it; Fast DDS tools show it).
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("no DDS participant profile '" + profile + "' in " + profiles_file_ + " (missing profile name?)");
  qos.name(process_name_);
  const std::string security_dir =
      !options.security_dir.empty() ? options.security_dir : env_or("NR5G_SECURITY_DIR", "");
  if (!security_dir.empty()) {
    create_secure(qos, security_dir, options);
  } else {
    participant_ =
        factory->create_participant(static_cast<fdds::DomainId_t>(domain_), qos, &discovery_, fdds::StatusMask::none());
  }
  if (!participant_)
    throw DdsError("cannot create DDS participant from profile '" + profile + "' in " + profiles_file_ +
                   " (missing profile name?)");
  // Entity names show up in Fast DDS tools; the process name is the useful one.
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create DDS publisher/subscriber");
  spdlog::info("DDS participant '{}' on domain {} from profile '{}' ({})", process_name_, domain_, profile,
               profiles_file_);
}

namespace {
const char* retcode_name(const ReturnCode_t& rc) {
  switch (rc()) {
    case ReturnCode_t::RETCODE_OK:
      return "RETCODE_OK";
    case ReturnCode_t::RETCODE_ERROR:
      return "RETCODE_ERROR";
    case ReturnCode_t::RETCODE_UNSUPPORTED:
      return "RETCODE_UNSUPPORTED";
    case ReturnCode_t::RETCODE_BAD_PARAMETER:
      return "RETCODE_BAD_PARAMETER";
    case ReturnCode_t::RETCODE_PRECONDITION_NOT_MET:
      return "RETCODE_PRECONDITION_NOT_MET";
    case ReturnCode_t::RETCODE_OUT_OF_RESOURCES:
      return "RETCODE_OUT_OF_RESOURCES";
    case ReturnCode_t::RETCODE_NOT_ENABLED:
      return "RETCODE_NOT_ENABLED";
    case ReturnCode_t::RETCODE_IMMUTABLE_POLICY:
      return "RETCODE_IMMUTABLE_POLICY";
    case ReturnCode_t::RETCODE_INCONSISTENT_POLICY:
      return "RETCODE_INCONSISTENT_POLICY";
    case ReturnCode_t::RETCODE_ALREADY_DELETED:
      return "RETCODE_ALREADY_DELETED";
    case ReturnCode_t::RETCODE_TIMEOUT:
      return "RETCODE_TIMEOUT";
    case ReturnCode_t::RETCODE_NO_DATA:
      return "RETCODE_NO_DATA";
    case ReturnCode_t::RETCODE_ILLEGAL_OPERATION:
      return "RETCODE_ILLEGAL_OPERATION";
    default:
      return "RETCODE_?";
  }
}
}  // namespace

void Participant::create_secure(fdds::DomainParticipantQos& qos, const std::string& dir, const Options& options) {
  security_identity_ =
      !options.security_identity.empty() ? options.security_identity : env_or("NR5G_SECURITY_IDENTITY", process_name_);
  const SecurityFiles files = security_files(dir, security_identity_);
  add_security_properties(qos, files);
  // Created disabled, then enabled: enable() is where the security plugins
  // validate the files, and it returns the DDS return code.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  static std::mutex factory_mutex;
  std::lock_guard<std::mutex> lock(factory_mutex);
  fdds::DomainParticipantFactoryQos fq;
  factory->get_qos(fq);
  const bool autoenable = fq.entity_factory().autoenable_created_entities;
  fq.entity_factory().autoenable_created_entities = false;
  factory->set_qos(fq);
  participant_ =
      factory->create_participant(static_cast<fdds::DomainId_t>(domain_), qos, &discovery_, fdds::StatusMask::none());
  fq.entity_factory().autoenable_created_entities = autoenable;
  factory->set_qos(fq);
  if (!participant_)
    throw DdsError("DDS-Security: cannot create the participant of identity '" + security_identity_ + "'");
  const ReturnCode_t rc = participant_->enable();
  if (rc != ReturnCode_t::RETCODE_OK) {
    factory->delete_participant(participant_);
    participant_ = nullptr;
    const std::string why = diagnose_security(files);
    throw DdsError("DDS-Security refused the participant of identity '" + security_identity_ + "': enable() returned " +
                   retcode_name(rc) + "; " +
                   (why.empty() ? "the files pass OpenSSL's checks (" + files.certificate + ", " + files.permissions +
                                      ", " + files.governance + "); see the Fast DDS log above"
                                : why));
  }
  spdlog::info("DDS-Security on: identity '{}' ({}), permissions {}", security_identity_, files.certificate,
               files.permissions);
}

namespace detail {

void DiscoveryListener::on_participant_discovery(fdds::DomainParticipant*,
                                                 eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status != Status::DISCOVERED_PARTICIPANT && info.status != Status::CHANGED_QOS_PARTICIPANT) return;
  ParticipantPrefix p{};
  std::copy(info.info.m_guid.guidPrefix.value, info.info.m_guid.guidPrefix.value + p.size(), p.begin());
  std::lock_guard<std::mutex> lock(m_);
  names_[p] = info.info.m_participantName.to_string();
}

std::optional<std::string> DiscoveryListener::name_of(const ParticipantPrefix& p) const {
  std::lock_guard<std::mutex> lock(m_);
  const auto it = names_.find(p);
  if (it == names_.end()) return std::nullopt;
  return it->second;
}

}  // namespace detail

Participant::~Participant() {
  alive_.reset();  // endpoints destroyed after this point must not touch DDS
  if (participant_) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

ParticipantPrefix Participant::prefix() const {
  ParticipantPrefix p{};
  const auto& g = participant_->guid().guidPrefix;
  std::copy(g.value, g.value + p.size(), p.begin());
  return p;
}

std::shared_ptr<EndpointCounters> Participant::make_counters(const std::string& topic, bool is_writer) {
  auto c = std::make_shared<EndpointCounters>(topic, is_writer);
  std::lock_guard<std::mutex> lock(counters_mutex_);
  counters_.push_back(c);
  return c;
}

std::vector<std::shared_ptr<EndpointCounters>> Participant::counters() const {
  std::lock_guard<std::mutex> lock(counters_mutex_);
  return counters_;
}

std::optional<uint32_t> Participant::received(const std::string& topic, const ParticipantPrefix& source) const {
  std::lock_guard<std::mutex> lock(counters_mutex_);
  std::optional<uint32_t> out;
  for (const auto& c : counters_)
    if (!c->is_writer() && c->tracks_writers && c->live && c->topic() == topic)
      out = std::max(out.value_or(0), c->received_from(source));
  return out;
}

fdds::Topic* Participant::find_topic(const std::string& name) {
  for (fdds::Topic* t : topics_)
    if (t->get_name() == name) return t;
  return nullptr;
}

fdds::Topic* Participant::create_topic(const std::string& name, fdds::TypeSupport& type) {
  if (participant_->register_type(type) != ReturnCode_t::RETCODE_OK && !participant_->find_type(type.get_type_name()))
    throw DdsError("cannot register DDS type " + type.get_type_name());
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create DDS topic " + name);
  topics_.push_back(t);
  return t;
}

fdds::DataWriter* Participant::create_writer(const TopicSpec& spec, fdds::Topic* t, fdds::DataWriterListener* l) {
  fdds::DataWriter* w = publisher_->create_datawriter_with_profile(t, spec.intent, l, fdds::StatusMask::all());
  if (!w)
    throw DdsError(std::string("cannot create DDS writer for ") + spec.name + " with QoS profile '" + spec.intent +
                   "' (is it defined in config/dds/qos.xml?" +
                   (security_identity_.empty() ? std::string(")")
                                               : "; DDS-Security is on: does identity '" + security_identity_ +
                                                     "' have it in its publish grant, common/dds/include/nr5g/dds/"
                                                     "access.hpp?)"));
  return w;
}

fdds::DataReader* Participant::create_reader(const TopicSpec& spec, fdds::Topic* t, fdds::DataReaderListener* l) {
  fdds::DataReader* r = subscriber_->create_datareader_with_profile(t, spec.intent, l, fdds::StatusMask::all());
  if (!r)
    throw DdsError(std::string("cannot create DDS reader for ") + spec.name + " with QoS profile '" + spec.intent +
                   "' (is it defined in config/dds/qos.xml?" +
                   (security_identity_.empty() ? std::string(")")
                                               : "; DDS-Security is on: does identity '" + security_identity_ +
                                                     "' have it in its subscribe grant, common/dds/include/nr5g/dds/"
                                                     "access.hpp?)"));
  return r;
}

}  // namespace nr5g::dds
