<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS 2.9 XML profiles of the swarm. Checked against the 2.9.1
  fastRTPS_profiles.xsd AND the 2.9.1 parser, which disagree in one place: the
  XSD lists <userTransports> entries as <id>, the parser (getXMLTransports)
  accepts only <transport_id>, so the entries below are <transport_id> and an
  XSD validator flags exactly those lines.
  Loaded by swarm::dds::Participant BEFORE any QoS is read: Fast DDS 2.9 only
  applies XML after load_profiles() / load_XML_profiles_file(), and anything
  edited in code before that is lost.

  Participant profiles
    swarm_loopback          default. One host only; nothing leaves 127.0.0.0/8.
    swarm_discovery_server  several hosts, discovery through a Fast DDS discovery
                            server (fastdds discovery -i 0 -l <ip> -p <port>).
                            Its address comes from Participant::Config or from
                            the env var SWARM_DDS_DISCOVERY_SERVER="<ip>[:<port>]"
                            (port default 11811); the locator below is only a
                            placeholder that the code replaces.
    swarm_multicast         several hosts on one LAN, SIMPLE multicast discovery
                            on ONE interface, whose IPv4 address comes from
                            Participant::Config or the env var
                            SWARM_DDS_INTERFACE; the code refuses to start
                            without it.
    swarm_unicast           several hosts, SIMPLE discovery by unicast to the
                            peer hosts listed in SWARM_DDS_PEERS="<ip>,<ip>..."
                            on the one interface of SWARM_DDS_INTERFACE; no
                            multicast (docker networks, DDS-Security).
  The three multi-host profiles are refused by Participant unless chosen
  explicitly (Config::profile or SWARM_DDS_PROFILE).

  Endpoint profiles ("publisher" = DataWriter, "subscriber" = DataReader; 2.9
  also parses <data_writer>/<data_reader> but its XSD only knows these names)
    swarm_stream_writer / swarm_stream_reader  default; per-step streams: clock,
                                               leader, state, error, command,
                                               telemetry.
    swarm_status_writer / swarm_status_reader  swarm/status, latched.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Shared memory: same-host data without the IP stack. Registered FIRST
           in every userTransports list: Fast DDS gives each remote locator to
           the first transport that accepts it, so same-host readers get SHM. -->
      <transport_descriptor>
        <transport_id>swarm_shm</transport_id>
        <type>SHM</type>
        <!-- 8 MiB per participant (default 512 KiB): with 500 controllers in
             one process, a telemetry batch of a few steps is megabytes, and a
             full segment made its stream samples wait for the next
             heartbeat's repair (100 ms steps, docs/benchmarks.md). -->
        <segment_size>8388608</segment_size>
        <port_queue_capacity>2048</port_queue_capacity>
        <!-- 30 s (default 1 s): how long a port's listener may be stalled
             before the other processes mark the port broken and Fast DDS
             regenerates it. A process stopped for a while (SIGSTOP, a
             debugger, a starved CPU) is no dead one: the run's own rule names
             it gone after 3 s of silence and it may rejoin, and 2.9's
             regeneration can lose what is sent during it (a 1.5 s to 3 s
             freeze under a flood of samples left an agent deaf to its
             neighbours, tests/integration/security_test.sh). A dead process's
             port is found by its released file lock when opened, and until
             then a full queue only drops (reliability repairs). The cost:
             opening, for the first time, the port of a process stalled in
             its wait blocks the opener up to this long. -->
        <healthy_check_timeout_ms>30000</healthy_check_timeout_ms>
      </transport_descriptor>
      <!-- UDPv4 bound to loopback only. maxInitialPeersRange 64: an initial
           peer without a port expands to the metatraffic ports of participant
           ids 0..63, so up to 64 participants per domain on one host find each
           other without multicast (default 4). -->
      <transport_descriptor>
        <transport_id>swarm_udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <!-- UDPv4 on every interface, for the discovery-server client. -->
      <transport_descriptor>
        <transport_id>swarm_udp_any</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <!-- UDPv4 for multicast discovery. Its whitelist is EMPTY here on purpose:
           Participant copies this descriptor and whitelists exactly the
           interface given at run time (the XML cannot read env vars). -->
      <transport_descriptor>
        <transport_id>swarm_udp_multicast</transport_id>
        <type>UDPv4</type>
        <TTL>1</TTL>
      </transport_descriptor>
      <!-- UDPv4 for unicast discovery across hosts (swarm_unicast). Its
           whitelist is set at run time, like swarm_udp_multicast's; an
           initial peer without a port expands to participant ids 0..63 of
           that host (as swarm_udp_loopback). -->
      <transport_descriptor>
        <transport_id>swarm_udp_unicast</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="swarm_loopback" is_default_profile="true">
      <rtps>
        <name>swarm</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_shm</transport_id>
          <transport_id>swarm_udp_loopback</transport_id>
        </userTransports>
        <!-- defaultUnicastLocatorList is left empty on purpose: the transports
             then announce one SHM locator plus UDPv4 127.0.0.1 (the whitelist
             leaves nothing else). A 2.9 XML locator cannot name SHM, so an
             explicit list would switch SHM off for user data. -->
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <!-- Participant lease 1 h: on one host a participant is dropped
                 only when it says goodbye. Fast DDS 2.9.1 asserts (and aborts
                 the process) when a participant's goodbye and the lease timer
                 of that participant meet (PDP.cpp:1140,
                 check_remote_participant_liveliness): with 50 agents leaving
                 together and a 2 s lease this killed an agent in 6 runs of 7.
                 A process that dies without a goodbye (SIGKILL, crash) is
                 named by its silence instead (3 s without a sample or a
                 status heartbeat, see swarm_stream_writer). -->
            <leaseDuration><sec>3600</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
            <!-- Faster start: 10 announcements 50 ms apart (default 5 x 100 ms). -->
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <!-- Unicast metatraffic on loopback; metatrafficMulticastLocatorList
               is absent, and a non-empty unicast list stops Fast DDS from
               adding the default 239.255.0.1 multicast locator. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <!-- No port: expanded to maxInitialPeersRange ports (see above).
               A non-empty list also replaces the default multicast peer. -->
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="swarm_discovery_server">
      <rtps>
        <name>swarm</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_shm</transport_id>
          <transport_id>swarm_udp_any</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <!-- Lease 1 h, as on one host (swarm_loopback): Fast DDS 2.9.1's
                 lease race (PDP.cpp:1140) aborted an agent across hosts too.
                 A host that drops off the network is named by its processes'
                 silence (3 s without a sample or a status heartbeat). -->
            <leaseDuration><sec>3600</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
            <discoveryServersList>
              <!-- Prefix of server id 0 (fastdds discovery -i 0). Address and
                   port are placeholders, replaced by Participant. -->
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <clientAnnouncementPeriod><nanosec>250000000</nanosec></clientAnnouncementPeriod>
          </discovery_config>
          <!-- Unicast on every interface (no address = any); present so that
               Fast DDS does not add its 239.255.0.1 multicast default: a
               client needs no multicast. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4/></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="swarm_multicast">
      <rtps>
        <name>swarm</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_shm</transport_id>
          <transport_id>swarm_udp_multicast</transport_id>
        </userTransports>
        <builtin>
          <!-- Default locators: metatraffic multicast 239.255.0.1, unicast on
               the whitelisted interface; initial peer = the multicast group.
               After discovery, endpoints talk unicast (avoid_builtin_multicast). -->
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <!-- As for the discovery-server client: lease 1 h, a lost host is named by its silence. -->
            <leaseDuration><sec>3600</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
        </builtin>
      </rtps>
    </participant>

    <!-- Several hosts without multicast: SIMPLE discovery sent by unicast to a
         list of peer hosts. Participant whitelists the one interface given at
         run time ($SWARM_DDS_INTERFACE), announces its metatraffic on it and
         takes the initial peers from $SWARM_DDS_PEERS (the hosts' addresses,
         this one's too). No multicast at all: the choice for networks that do
         not route it (docker's internal networks) and for DDS-Security across
         hosts, whose handshakes Fast DDS 2.9.1 leaves unfinished in most
         multicast-discovered runs (docs/known-issues.md). -->
    <participant profile_name="swarm_unicast">
      <rtps>
        <name>swarm</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_shm</transport_id>
          <transport_id>swarm_udp_unicast</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <!-- As for the discovery-server client: lease 1 h, a lost host is named by its silence. -->
            <leaseDuration><sec>3600</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
        </builtin>
      </rtps>
    </participant>

    <!--
      Per-step streams. The control loop is lock-step: each instance gets one
      sample per step and readers take it inside on_data_available.
      * RELIABLE: a lost Command or State would stall or corrupt a step.
      * KEEP_LAST 32 (not KEEP_ALL): the writer never blocks and never fails
        because a reader is slow; with KEEP_ALL and the default resource
        limits (max_samples_per_instance 400) write() fails at the 400th
        unacknowledged sample. 32 steps absorb a scheduler hiccup of a busy
        2-core host, after which the reader skips the oldest samples instead
        of back-pressuring the plant. A lock-step loop needs 1-2.
      * VOLATILE: a late joiner must not replay old steps.
      * resource limits: max_instances 128 (default 10, which a reader of a
        keyed topic with more than 10 vehicles would hit), max_samples =
        max_instances x depth.
      * heartbeat 100 ms on one host; NACK and heartbeat responses without
        delay. Shared memory does not lose samples, so the heartbeat only
        paces acknowledgements, and each one costs every matched reader a
        wake-up and an ACKNACK: with 50 vehicles a 2 ms heartbeat made the
        run 5x slower (0.19x against 1.04x real time, docs/benchmarks.md).
      * nackSupressionDuration 10 ms on one host (0 across hosts). Fast DDS
        2.9 restarts a reader proxy's NACK-suppression timer for every sample
        it sends (ReaderProxy::from_unsent_to_status), and a restart only
        wakes the event thread when the timer is idle. With 0 the timer fires
        at once, so every sample to every reader woke the writer process's
        event thread, which then fought the sending thread for the writer's
        mutex: with 10 ms it wakes at most 100 times a second per reader. The
        cost is that a NACK for a sample younger than 10 ms is ignored: on
        shared memory nothing is lost, and the next heartbeat's NACK repairs
        a lost UDP packet. Paper scenario: 19x -> 26-29x real time
        (docs/benchmarks.md).
      * swarm_stream_writer_lan (chosen by Writer when the participant is not
        loopback-only): the same with a 2 ms heartbeat and no NACK
        suppression, so that a lost packet
        is repaired within a few ms. Measured with 20% random loss on one
        host's link (tests/integration/multihost_test.sh): 20 s of the paper
        scenario took 61 s with a 10 ms heartbeat and 1 ms delays, 14 s with
        2 ms and no delays (2 s without loss).
      * liveliness left at its default (AUTOMATIC, infinite). A process
        that dies without a goodbye is named by silence instead: an agent
        that waits sends a status heartbeat every second, and whoever waits
        for it counts a vehicle silent for 3 s as gone (runtime::StatusBoard,
        docs/dds.md). Writer liveliness could not do it in 2.9: AUTOMATIC
        writers keep each other alive (fixed upstream in 2.10+,
        eProsima/Fast-DDS#4373), and a MANUAL_BY_TOPIC assert_liveliness()
        with nothing unacknowledged did not always reach a remote reader, so
        a live, waiting agent was once named gone.
      * SYNCHRONOUS publish mode: write() sends from the caller's thread, no
        extra thread hop.
      * data_sharing OFF: samples are < 1 KiB, so zero-copy buys nothing; every
        sample goes through the transports above (the ones the loopback guard
        checks), the same path as a multi-host run.
    -->
    <publisher profile_name="swarm_stream_writer" is_default_profile="true">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>128</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><nanosec>10000000</nanosec></max_blocking_time>
        </reliability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialHeartbeatDelay><nanosec>5000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><nanosec>10000000</nanosec></nackSupressionDuration>
      </times>
    </publisher>
    <!-- swarm_stream_writer for several hosts: 2 ms heartbeat (see swarm_stream_writer). -->
    <publisher profile_name="swarm_stream_writer_lan">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>128</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><nanosec>10000000</nanosec></max_blocking_time>
        </reliability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialHeartbeatDelay><nanosec>5000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><nanosec>0</nanosec></nackSupressionDuration>
      </times>
    </publisher>

    <subscriber profile_name="swarm_stream_reader" is_default_profile="true">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>128</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <!-- Answer heartbeats at once (default 5 ms) and send the first
             ACKNACK 5 ms after matching (default 70 ms). -->
        <initialAcknackDelay><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </subscriber>

    <!--
      swarm/status: a state, not an event stream.
      * TRANSIENT_LOCAL + KEEP_LAST 1 per instance (instance = role, id): a
        monitor or leader that starts late still gets every process's latest
        status; an overwritten intermediate state (ready -> running) is fine.
      * max_instances 10016: one per controller (at most 10000, the
        loader's limit) plus leader, plant, monitor; allocated as they come.
      * Same reliability timing as the streams: heartbeat 100 ms on one host
        (every controller has a status writer: with 1000 controllers in one
        process a 2 ms heartbeat kept its event thread busy and its status
        reader starved), 2 ms across hosts (swarm_status_writer_lan).
    -->
    <publisher profile_name="swarm_status_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>10016</max_samples>
          <max_instances>10016</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><nanosec>10000000</nanosec></max_blocking_time>
        </reliability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialHeartbeatDelay><nanosec>5000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><nanosec>10000000</nanosec></nackSupressionDuration>
      </times>
    </publisher>
    <!-- swarm_status_writer for several hosts: 2 ms heartbeat, no NACK suppression (a lost status is repaired at once). -->
    <publisher profile_name="swarm_status_writer_lan">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>10016</max_samples>
          <max_instances>10016</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><nanosec>10000000</nanosec></max_blocking_time>
        </reliability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialHeartbeatDelay><nanosec>5000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><nanosec>0</nanosec></nackSupressionDuration>
      </times>
    </publisher>

    <subscriber profile_name="swarm_status_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>10016</max_samples>
          <max_instances>10016</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </subscriber>
    <!--
      swarm/telemetry/<id> and swarm/fleet: the run log. Lossless on purpose: KEEP_ALL with a
      bounded history, so a slow monitor applies back-pressure (write() blocks
      up to 5 s, then fails and is counted) instead of losing samples, as
      KEEP_LAST would. 2000 samples per instance = 2000 batches (telemetry:
      32000 steps; swarm/fleet: 32000 steps for 5 vehicles, 10000 for 50);
      acknowledgements come every heartbeat (100 ms; 2 ms across hosts), so the history drains.
    -->
    <publisher profile_name="swarm_log_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>8000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>5</sec></max_blocking_time>
        </reliability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialHeartbeatDelay><nanosec>5000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><nanosec>10000000</nanosec></nackSupressionDuration>
      </times>
    </publisher>
    <!-- swarm_log_writer for several hosts: 2 ms heartbeat (see swarm_stream_writer). -->
    <publisher profile_name="swarm_log_writer_lan">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>8000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>5</sec></max_blocking_time>
        </reliability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialHeartbeatDelay><nanosec>5000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><nanosec>0</nanosec></nackSupressionDuration>
      </times>
    </publisher>
    <subscriber profile_name="swarm_log_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>8000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><nanosec>5000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </subscriber>
  </profiles>
  <!-- Intra-process delivery OFF: samples between entities of one process (the
       controllers of one swarm_agent with several ids) go through the transports like any
       others. With it ON (the 2.9 default) a write() runs the other reader's
       listener in the writer's thread, inside the writer's listener: two
       receive threads (shared memory and UDP, as in a multi-host run) could
       then take two controllers' locks in opposite orders and deadlock. -->
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
</dds>
