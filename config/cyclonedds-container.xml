<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS profile for containers on a Docker bridge network (docker/compose.yaml).
     Bridge networks do not carry multicast reliably, so discovery is unicast: every
     participant sends SPDP to the peers listed in HPPM_DDS_PEERS (comma-free, one host name
     or address; the compose file sets it to the server's service name "hppmd" for clients).
     The server needs no peer: it answers the locators each client announces.
     Not used by tests or CI: those use cyclonedds-loopback.xml only. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface autodetermine="true"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${HPPM_DDS_PEERS:-localhost}"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize max="8MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
