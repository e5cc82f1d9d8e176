<?xml version="1.0" encoding="UTF-8"?>
<!--
  canyon's DDS Security profile (Cyclone DDS 0.10): config/cyclonedds-loopback.xml plus the
  authentication, access-control and crypto plugins Debian's libddsc ships. Only participants with
  an identity the CA signed and a grant in the signed permissions document take part; discovery,
  liveliness and data are encrypted. scripts/make-security writes the files it names into a
  directory; a program picks its identity with two variables:
    CANYON_SECURITY_DIR       that directory (absolute path)
    CANYON_SECURITY_IDENTITY  server, or one of the client names given to make-security
  and runs with CYCLONEDDS_URI=file://<this file>. CANYON_DDS_SECURITY_LIBS overrides where the
  plugins are (default: Debian's /usr/lib/x86_64-linux-gnu/libddsc0debian).
  Loopback only and no multicast, as in the open profile (docs/reliability.md).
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
    <Security>
      <Authentication>
        <Library path="${CANYON_DDS_SECURITY_LIBS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_auth.so"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${CANYON_SECURITY_DIR}/ca_cert.pem</IdentityCA>
        <IdentityCertificate>file:${CANYON_SECURITY_DIR}/${CANYON_SECURITY_IDENTITY}_cert.pem</IdentityCertificate>
        <PrivateKey>file:${CANYON_SECURITY_DIR}/${CANYON_SECURITY_IDENTITY}_key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="${CANYON_DDS_SECURITY_LIBS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_ac.so"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${CANYON_SECURITY_DIR}/ca_cert.pem</PermissionsCA>
        <Governance>file:${CANYON_SECURITY_DIR}/governance.p7s</Governance>
        <Permissions>file:${CANYON_SECURITY_DIR}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="${CANYON_DDS_SECURITY_LIBS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_crypto.so"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
