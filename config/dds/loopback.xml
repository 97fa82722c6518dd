<?xml version="1.0" encoding="UTF-8" ?>
<!--
  helix default DDS participant profile: every participant (helixd, helixctl, the simulated
  driver, the tests) talks UDP on 127.0.0.1 only, with no multicast at all.
  - useBuiltinTransports=false: the builtin UDP transport would announce on 239.255.0.1.
  - one UDPv4 transport whitelisted to 127.0.0.1;
  - discovery (metatraffic) unicast on 127.0.0.1, no port: ports follow the domain id and the
    participant id (7400 + 250 * domain + 10 + 2 * participant);
  - initial peers 127.0.0.1, no port: pings participant ids 0 .. maxInitialPeersRange - 1 on
    this host, so up to 16 helix processes find each other in one domain.
  Code must create participants FROM this profile (create_participant_with_profile); a QoS
  built in code ignores it and multicasts.
  For a network of hosts, see the README: put this host's address in the whitelist and the
  metatraffic locator, and list the other hosts as initial peers.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>helix_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- 4 MB receive buffers (the kernel caps them at net.core.rmem_max: 4 MB on the
             build VM, 208 KB on a stock kernel). With the default a flooded reader's socket
             dropped ~18% of the datagrams (RcvbufErrors), NACK repair fell behind and in 1 of
             6 runs of 2 x 20000 requests the reply history overwrote 10061 replies a client had
             not acknowledged; with 4 MB: 0 lost in 9 runs. -->
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="helix_loopback" is_default_profile="true">
      <rtps>
        <name>helix</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>helix_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- Announce this participant every 250 ms, not Fast DDS's 3 s: a new participant
               (helixctl) learns of helixd only from helixd's next announcement (2.9.1 does not
               answer a new participant at once), so with 3 s a helixctl waited 0-3 s for its
               first match (2.3-2.8 s in 4 of 6 runs); with 250 ms at most 0.18 s in 8 runs. -->
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>250000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
