<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS, loopback only (the counterpart of local.xml): the loopback
  interface, no multicast, unicast discovery to 127.0.0.1, participant
  indices 0..31 probed there so the Fast DDS processes (which take indices
  0, 1, 2, ... on this host) are all reached, and a 1 s SPDP interval (the
  default 30 s makes discovery slower than a test). Fast DDS must use UDP
  on 127.0.0.1 for this to work: its shared-memory transport does not
  interoperate, and local.xml offers UDP beside SHM, so it does.
  Used by deploy/cyclone/nr5g_cyclone_sub (--config / NR5G_CYCLONE_CONFIG)
  or any Cyclone program with CYCLONEDDS_URI=file://$PWD/config/dds/cyclone_local.xml.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <SPDPInterval>1s</SPDPInterval>
    </Discovery>
  </Domain>
</CycloneDDS>
