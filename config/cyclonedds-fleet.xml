<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS profile for several hppmd and their clients on a Docker bridge network
     (docker/compose.yaml). Like cyclonedds-container.xml (no multicast on a bridge, unicast
     discovery), but with up to three peers, so that the servers also find each other (they
     exchange maps on the registry topic): HPPM_DDS_PEER_1..3, one host name or address each
     (compose sets the three server service names; an unset one falls back to localhost).
     Secured: give config/security/cyclonedds-secure.xml after it in CYCLONEDDS_URI.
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
        <Peer address="${HPPM_DDS_PEER_1:-localhost}"/>
        <Peer address="${HPPM_DDS_PEER_2:-localhost}"/>
        <Peer address="${HPPM_DDS_PEER_3:-localhost}"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize max="8MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
