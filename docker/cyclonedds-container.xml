<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS (0.10) configuration for canyon containers on one container network. Unicast only:
  every participant sends discovery to the peers listed here, by address or by service name
  (compose resolves service names). docker/test sets the CANYON_PEER_* variables to the fixed
  addresses it gives each container on its own internal network; compose leaves the defaults.
  CANYON_DDS_INTERFACE names the container's interface on that network (eth0 by default).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${CANYON_DDS_INTERFACE:-eth0}" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>10</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${CANYON_PEER_SERVER:-server}"/>
        <Peer address="${CANYON_PEER_REPLAY:-replay}"/>
        <Peer address="${CANYON_PEER_RECORD:-record}"/>
        <Peer address="${CANYON_PEER_CTL:-ctl}"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
