<?xml version="1.0" encoding="UTF-8"?>
<!--
  Multi-host profile, simple discovery with unicast peers (a TEMPLATE).
  Fast DDS 2.9 XML cannot read environment variables, so this file carries
  two placeholders that nr5g_launch fills in from the stack's variables
  (deploy/stacks/robot_host.yaml, mec_host.yaml: files:) and writes to its
  run directory, where the processes load it (NR5G_DDS_PROFILES):
    local_address  this host's address on the robot-MEC network; the only
                   interface DDS uses (interfaceWhiteList)
    peer_address   the other host; discovery (SPDP) is sent to it unicast
  To use it by hand, copy it and replace the two placeholders.

  What it does: builtin transports off (no shared memory: it cannot cross
  hosts, and a process must not believe it can reach a peer through it),
  one UDPv4 transport whitelisted to local_address, no multicast anywhere
  (no multicast locators; initial peers are unicast), discovery announced to
  this host and the peer, participant indices 0..31 on each.
  More than two hosts: add one initialPeersList locator per host.
  Ports (UDP, per host, domain D): 7410+250*D .. 7473+250*D (docs/deploy.md).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>nr5g_udp_host</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>  <!-- 4 MiB, capped by net.core.rmem_max (config/dds/local.xml) -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>${local_address}</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="nr5g_multihost">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>nr5g_udp_host</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements><count>5</count><period><sec>0</sec><nanosec>200000000</nanosec></period></initialAnnouncements>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${local_address}</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>${local_address}</address></udpv4></locator>
            <locator><udpv4><address>${peer_address}</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>${local_address}</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
