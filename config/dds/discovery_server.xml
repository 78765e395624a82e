<?xml version="1.0" encoding="UTF-8"?>
<!--
  Multi-host profile through a Fast DDS Discovery Server (a TEMPLATE, like
  multihost_unicast.xml; nr5g_launch fills in the placeholders):
    local_address  this host's address; the only interface DDS uses
    ds_address     where the discovery server listens (`fastdds discovery
    ds_port        -i 0 -l ds_address -p ds_port`, started by the stack that
                   sets discovery_server.enabled, e.g. mec_host.yaml)
  Every process is a CLIENT of server id 0 (GUID prefix
  44.53.00.5f.45.50.52.4f.53.49.4d.41): it sends its discovery data to the
  server only and learns its peers from it; user data still flows directly
  between the processes over UDPv4 on local_address. No multicast, no shared
  memory. Note: with a discovery server the DDS domain id does not separate
  stacks; use one server (port) per stack.
  Introspection tools that must see every topic need SUPER_CLIENT; the
  nr5g tools only read topics they subscribe to, so CLIENT is enough.

  The server itself (profile nr5g_discovery_server, which nr5g_launch passes
  as `fastdds discovery -x nr5g_discovery_server@FILE`) must be whitelisted
  to ds_address as well: with its builtin transports it binds 0.0.0.0 and,
  seeing a client on its own host, rewrites that client's address to
  127.0.0.1, where our clients (whitelisted to local_address) do not listen:
  discovery then silently never completes for the server's own host.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>nr5g_udp_host</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>  <!-- 4 MiB, capped by net.core.rmem_max (config/dds/local.xml) -->
        <interfaceWhiteList>
          <address>${local_address}</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>nr5g_udp_server</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>  <!-- 4 MiB, capped by net.core.rmem_max (config/dds/local.xml) -->
        <interfaceWhiteList>
          <address>${ds_address}</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="nr5g_discovery_server">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>nr5g_udp_server</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${ds_address}</address><port>${ds_port}</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>${ds_address}</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>

    <participant profile_name="nr5g_multihost">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>nr5g_udp_host</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>${ds_address}</address><port>${ds_port}</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <!-- retry the server every 0.25 s until it answers (default 0.45 s) -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${local_address}</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>${local_address}</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
