<?xml version="1.0" encoding="UTF-8"?>
<!--
  canyon's bundled Cyclone DDS configuration (0.10): loopback only.
  Used whenever CYCLONEDDS_URI is unset (see idl/dds_config.h). Every participant on this host
  talks over 127.0.0.1 by unicast; nothing is sent on any other interface and no multicast is used.
  Discovery: each process takes a free participant index (ports 7400 + 250*domain + 10 + 2*index)
  and sends SPDP to the peer 127.0.0.1 on the ports of indices 0..MaxAutoParticipantIndex, which is
  how processes on one host find each other without multicast. MaxAutoParticipantIndex bounds how
  many DDS processes (server, replay, ctl, record, tests) can share one domain on this host.
  For a real network, point CYCLONEDDS_URI at your own file instead (docs/dds.md).
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
