<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback-only Cyclone DDS profile: interface lo, no multicast, unicast discovery to
     127.0.0.1. Used by every test, benchmark, CI run and local demo. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize max="8MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
