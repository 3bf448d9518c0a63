<?xml version="1.0" encoding="UTF-8"?>
<!--
  ActiveGrasp-DDS default profile: everything stays on this host.
  - No built-in transports (they would multicast discovery out of the external interface).
  - UDPv4 bound to 127.0.0.1 only, discovery by unicast to initial peer 127.0.0.1 (no multicast
    locators), maxInitialPeersRange raised so that up to 64 participants per domain find each other.
  - SHM with a 32 MiB segment: the default 512 KiB segment silently drops RGB-D-sized samples.
    Its port watchdog stays at Fast DDS's 1 s: 10 s (tried) kept peers pushing into a killed
    process's old port for that long, so a restarted service missed its first map.
  Every binary of the project uses this participant profile (compiled in) unless given another
  file with the dds-profile flag or AGDDS_DDS_PROFILE; such a file must define a participant profile
  named "agdds_participant". QoS classes live in qos.xml and are always loaded.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>agdds_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <maxMessageSize>16777216</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>agdds_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="agdds_participant">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>agdds_shm</transport_id>
          <transport_id>agdds_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- An explicit unicast list and no multicast list: discovery never uses multicast. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

  </profiles>
</dds>
