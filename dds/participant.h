// swarm::dds::Participant: one Fast DDS DomainParticipant built from the XML
// profiles in dds/profiles/swarm_profiles.xml, with one Publisher and one
// Subscriber, and the single place where types are registered and topics
// created.
//
// Order of construction (Fast DDS 2.9 ignores XML until it is loaded, and
// get_default_participant_qos() returns the built-in defaults until then,
// which multicast on every interface):
//   1. load the default XML and then the swarm profiles file,
//   2. read the QoS of the chosen participant profile,
//   3. apply the overrides made in code (name, discovery server, interface,
//      the DDS-Security properties of a key folder),
//   4. GUARD: refuse a QoS that is not loopback-only unless a multi-host
//      profile was chosen explicitly,
//   5. create the participant (what create_participant_with_profile does in
//      2.9.1, with steps 3-4 in between),
//   6. for a loopback-only QoS, check that the sockets the participant opened
//      are bound to 127.0.0.0/8 only,
//   7. create the Publisher and the Subscriber.
// Every step is checked; failures throw (std::invalid_argument for bad
// configuration, std::runtime_error otherwise). The destructor calls
// delete_contained_entities() and deletes the participant.
#ifndef SWARM_DDS_PARTICIPANT_H_
#define SWARM_DDS_PARTICIPANT_H_

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace swarm {
namespace dds {

// Participant profiles of swarm_profiles.xml.
inline constexpr const char* kLoopbackProfile = "swarm_loopback";
inline constexpr const char* kDiscoveryServerProfile = "swarm_discovery_server";
inline constexpr const char* kMulticastProfile = "swarm_multicast";
inline constexpr const char* kUnicastProfile = "swarm_unicast";
// Endpoint profiles of swarm_profiles.xml.
inline constexpr const char* kStreamWriterProfile = "swarm_stream_writer";
inline constexpr const char* kStreamReaderProfile = "swarm_stream_reader";
inline constexpr const char* kLogWriterProfile = "swarm_log_writer";
inline constexpr const char* kLogReaderProfile = "swarm_log_reader";
inline constexpr const char* kStatusWriterProfile = "swarm_status_writer";
inline constexpr const char* kStatusReaderProfile = "swarm_status_reader";

// Environment variables read when the matching Config field is empty.
inline constexpr const char* kEnvProfile = "SWARM_DDS_PROFILE";
inline constexpr const char* kEnvProfilesFile = "SWARM_DDS_PROFILES_FILE";
inline constexpr const char* kEnvDiscoveryServer = "SWARM_DDS_DISCOVERY_SERVER";
inline constexpr const char* kEnvInterface = "SWARM_DDS_INTERFACE";
inline constexpr const char* kEnvPeers = "SWARM_DDS_PEERS";
inline constexpr const char* kEnvSecurity = "SWARM_DDS_SECURITY";
// The RTPS participant id (0..119; default: the first free one). Set by `swarm
// run` for a restarted agent: the first free id is the dead process's, whose
// shared-memory port the others may already have given up on, and the new
// process then heard nothing at all (docs/known-issues.md).
inline constexpr const char* kEnvParticipantId = "SWARM_DDS_PARTICIPANT_ID";

// Any non-empty value: the participant prints to stderr every remote
// participant it discovers, loses or (with DDS-Security) authenticates or
// refuses, and every remote reader and writer it discovers; Fast DDS's own
// warnings are shown (default: errors only). For diagnosing discovery across
// hosts (docs/deployment.md).
inline constexpr const char* kEnvTrace = "SWARM_DDS_TRACE";

inline constexpr uint16_t kDefaultDiscoveryServerPort = 11811;

struct ParticipantConfig {
  uint32_t domain_id = 0;
  // Participant profile. Empty: $SWARM_DDS_PROFILE, else "swarm_loopback".
  // The multi-host profiles are accepted only when named here or in the env.
  std::string profile;
  // XML profiles file. Empty: $SWARM_DDS_PROFILES_FILE, else the file of the
  // source tree (absolute path compiled in as SWARM_DDS_DEFAULT_PROFILES_FILE).
  std::string profiles_file;
  // Participant name, as shown by discovery tools.
  std::string name = "swarm";
  // swarm_discovery_server only: "<ipv4>[:<port>]" of the discovery server
  // (server id 0, port default 11811). Empty: $SWARM_DDS_DISCOVERY_SERVER.
  std::string discovery_server;
  // swarm_multicast and swarm_unicast: IPv4 address of the one interface to
  // use. Empty: $SWARM_DDS_INTERFACE.
  std::string interface_ip;
  // swarm_unicast only: the IPv4 addresses of the hosts to discover,
  // separated by commas or spaces ("10.0.0.1,10.0.0.2"; this host's own
  // address too, for its other processes over UDP). Empty: $SWARM_DDS_PEERS.
  std::string peers;
  // DDS partition of the participant's Publisher and Subscriber (so of every
  // endpoint): entities match only within one partition. Empty: the default
  // partition. The processes of one run use runtime::RunPartition(run id).
  std::string partition;
  // DDS-Security (dds/security.h, docs/security.md): the key folder made by
  // `swarm keys` and this participant's identity in it ("plant", "agent-3").
  // Empty folder: $SWARM_DDS_SECURITY, else no security. A folder without an
  // identity is a configuration error.
  std::string security_dir;
  std::string security_identity;
};

class Participant {
 public:
  using Config = ParticipantConfig;

  explicit Participant(const Config& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Registers PubSubType's type (once) and returns the topic `name`, created
  // on first use. Throws std::invalid_argument if `name` exists with another
  // type, std::runtime_error if Fast DDS refuses.
  template <class PubSubType>
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& name);

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  uint32_t domain_id() const { return domain_id_; }
  const std::string& profile() const { return profile_; }
  const std::string& profiles_file() const { return profiles_file_; }
  const std::string& partition() const { return partition_; }
  bool loopback_only() const { return loopback_only_; }
  // The identity the participant authenticated as; empty without security.
  const std::string& security_identity() const { return security_identity_; }
  // What an endpoint that Fast DDS refused may say of the cause: under
  // DDS-Security, the identity's permissions; without it, "".
  std::string DeniedHint() const {
    return security_identity_.empty() ? std::string()
                                      : " (denied by the permissions of identity '" + security_identity_ + "'?)";
  }
  // Expires when the participant is destroyed; Writer and Reader hold it so
  // that they neither use nor delete entities of a destroyed participant.
  std::weak_ptr<void> alive_token() const { return alive_; }

 private:
  eprosima::fastdds::dds::Topic* GetTopicImpl(const std::string& name,
                                              eprosima::fastdds::dds::TypeSupport type);
  void Destroy();

  uint32_t domain_id_ = 0;
  std::string profile_;
  std::string profiles_file_;
  std::string partition_;
  bool loopback_only_ = false;
  std::string security_identity_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::shared_ptr<void> alive_;
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> trace_;
};

template <class PubSubType>
eprosima::fastdds::dds::Topic* Participant::GetTopic(const std::string& name) {
  return GetTopicImpl(name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
}

}  // namespace dds
}  // namespace swarm

#endif  // SWARM_DDS_PARTICIPANT_H_
