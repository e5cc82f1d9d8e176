<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS (2.9) profile for talking to canyon on this host only: the counterpart of
  config/cyclonedds-loopback.xml. Load it explicitly (canyon-fastdds-peer takes its path; your own
  program: DomainParticipantFactory::load_XML_profiles_file, or FASTRTPS_DEFAULT_PROFILES_FILE) and
  create the participant with profile "canyon_loopback".
  - One transport: UDPv4 restricted to 127.0.0.1 (interfaceWhiteList); the builtin transports
    (UDPv4 on every interface, shared memory) are off.
  - No multicast: discovery and user data use unicast locators on 127.0.0.1 only, and SPDP goes to
    the initial peer 127.0.0.1 on the RTPS well-known ports of participant ids 0..31
    (7400 + 250 * domain + 10 + 2 * id), the ports Cyclone's loopback config uses for its
    participant indices 0..30, so each side finds the other whichever starts first.
  For a real network write your own profile (docs/dds.md, "Other DDS implementations").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>canyon_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="canyon_loopback">
      <rtps>
        <name>canyon-fastdds-loopback</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>canyon_udp_loopback</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
